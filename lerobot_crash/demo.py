"""`lerobot-crash demo` (`make demo`): the whole paper on this machine, in one output folder.

    collect crashes in the training worlds (lerobot-crash collect, Algorithm 1)
    -> label (collect labels every trajectory as it cuts it: nothing left to do)
    -> train the crash classifier (lerobot-train --policy.type=crash_classifier, a CPU preset)
    -> record RGB-D pairs and train the depth baseline (lerobot-train --policy.type=depth_prediction)
    -> fly the benchmark (lerobot-crash benchmark: every method x the six test worlds x five poses)
    -> print Table 1

Every stage writes under ``--out`` (default ``outputs/demo``) and its full output to
``OUT/logs/<stage>.log``; a stage whose result is already there is skipped, so an interrupted demo
continues where it stopped (``--fresh`` starts over).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

# lerobot-train settings of the crash classifier that fit a 2-core CPU: MobileNetV3-small from scratch
# (ImageNet weights cannot be downloaded here) on 72 x 72 views (the frame's height), a learning rate
# for training from scratch, one loader worker.
CLASSIFIER_PRESET = (
    "--policy.backbone=mobilenet_v3_small",
    "--policy.pretrained_backbone_weights=null",
    "--policy.input_size=[72,72]",
    "--policy.optimizer_lr=1e-3",
    "--batch_size=32",
    "--num_workers=1",
)
# The depth network is small already (0.2 M weights).
DEPTH_PRESET = ("--batch_size=32", "--num_workers=1")
# lerobot-train's and the benchmark's lines worth showing while a stage runs.
# A progress bar (tqdm) is shown at most this often (s), and when it completes.
_BAR = re.compile(r"(?P<done>\d+)/(?P<total>\d+) \[")
_BAR_PERIOD_S = 30.0
_PROGRESS = re.compile(r"step:\S+ .*loss.*|\[benchmark\].*|\[depth dataset\].*|\S+: \d+ crashes, .* frames.*|End of training")


def _bin(name: str) -> str:
    """A console script of this Python's environment (the venv's, also when it is not on PATH)."""
    beside = Path(sys.executable).with_name(name)
    return str(beside) if beside.exists() else name


def run_stage(command: Sequence[str], log_path: Path, show: Callable[[str], None], threads: int) -> None:
    """Run a stage's command with ``threads`` torch threads, its whole output into the log and its
    progress lines to ``show``."""
    log_path.parent.mkdir(parents=True, exist_ok=True)
    # PASSIVE: idle OpenMP threads sleep instead of spinning on cores another stage needs.
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "MKL_NUM_THREADS": str(threads), "OMP_WAIT_POLICY": "PASSIVE"}
    with open(log_path, "w") as log:
        process = subprocess.Popen(list(command), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                   bufsize=1, env=env)
        assert process.stdout is not None
        last_bar = 0.0
        for line in process.stdout:
            log.write(line)
            for part in line.rstrip("\n").split("\r"):
                found = _PROGRESS.search(part)
                bar = _BAR.search(part)
                if found:
                    show(part[found.start():].strip())
                elif bar and (time.monotonic() - last_bar > _BAR_PERIOD_S or bar["done"] == bar["total"]):
                    last_bar = time.monotonic()
                    show(part.strip())
        code = process.wait()
    if code != 0:
        tail = "\n".join(log_path.read_text(errors="replace").splitlines()[-20:])
        raise RuntimeError(f"{command[0]} failed (exit {code}); its output is in {log_path}:\n{tail}")


def _checkpoint(train_dir: Path) -> Path:
    return train_dir / "checkpoints" / "last" / "pretrained_model"


class Demo:
    """The stages, their folders under ``out``, and the time each took."""

    STAGES = 6

    def __init__(self, args: argparse.Namespace):
        self.args = args
        self.out = Path(args.out)
        self.logs = self.out / "logs"
        self.crash_dataset, self.depth_dataset = self.out / "crash_dataset", self.out / "depth_dataset"
        self.classifier_dir = self.out / "train" / "crash_classifier"
        self.depth_dir = self.out / "train" / "depth_prediction"
        self.benchmark_dir = self.out / "benchmark"
        self.started = time.monotonic()
        self.timings: dict[str, float] = {}

    def stage(self, n: int, name: str, done: bool, command: Sequence[str], threads: int,
              clear: Path | None = None) -> None:
        """Run stage n unless its result is there; ``clear`` is an unfinished result to remove first."""
        prefix = f"[demo {n}/{self.STAGES} {name}]"
        show = lambda line: print(f"{prefix} {line}", flush=True)  # noqa: E731
        if done:
            show("already done, skipped (--fresh redoes it)")
            return
        show(f"started at {time.monotonic() - self.started:.0f} s")
        t0 = time.monotonic()
        if clear is not None and clear.exists():
            shutil.rmtree(clear)
        run_stage(command, self.logs / f"{n}_{name.replace(' ', '_')}.log", show, threads)
        self.timings[name] = round(time.monotonic() - t0, 1)
        show(f"done in {self.timings[name]:.0f} s")

    def train_command(self, policy_type: str, dataset: Path, repo_id: str, target: Path, steps: int,
                      preset: Sequence[str]) -> list[str]:
        return [_bin("lerobot-train"), f"--policy.type={policy_type}", "--policy.device=cpu",
                "--policy.push_to_hub=false", f"--dataset.repo_id={repo_id}", f"--dataset.root={dataset}",
                f"--steps={steps}", f"--save_freq={steps}", f"--log_freq={max(1, steps // 10)}", *preset,
                f"--output_dir={target}"]

    def collect(self) -> None:
        a = self.args
        self.stage(1, "collect", _complete(self.crash_dataset) and not (self.crash_dataset / ".collect").exists(),
                   [_bin("lerobot-crash"), "collect", f"--out={self.crash_dataset}", f"--crashes={a.crashes}",
                    f"--workers={a.jobs}"], threads=1)
        print(f"[demo 2/{self.STAGES} label] collect labelled every trajectory as it cut it at its collision "
              "(first N+ frames positive, last N- negative): nothing left to do", flush=True)

    def train_classifier(self, threads: int) -> None:
        self.stage(3, "train crash classifier", _checkpoint(self.classifier_dir).exists(),
                   self.train_command("crash_classifier", self.crash_dataset, "local/crash_indoor",
                                      self.classifier_dir, self.args.classifier_steps, CLASSIFIER_PRESET),
                   threads, clear=self.classifier_dir)

    def depth_baseline(self, threads: int) -> None:
        self.stage(4, "record depth pairs", _complete(self.depth_dataset),
                   [sys.executable, "-m", "lerobot_crash.policies.depth_prediction.depth_dataset",
                    f"--out={self.depth_dataset}", f"--frames={self.args.depth_frames}"],
                   threads, clear=self.depth_dataset)
        self.stage(5, "train depth baseline", _checkpoint(self.depth_dir).exists(),
                   self.train_command("depth_prediction", self.depth_dataset, "local/crash_depth", self.depth_dir,
                                      self.args.depth_steps, DEPTH_PRESET),
                   threads, clear=self.depth_dir)

    def benchmark(self) -> None:
        a = self.args
        self.stage(6, "benchmark", False,
                   [_bin("lerobot-crash"), "benchmark", f"--policy={_checkpoint(self.classifier_dir)}",
                    f"--depth-policy={_checkpoint(self.depth_dir)}", f"--out={self.benchmark_dir}",
                    f"--episodes={a.episodes}", f"--battery-s={a.battery_s}", f"--jobs={a.jobs}"], threads=1)

    def run(self) -> None:
        self.collect()
        # The classifier and the depth baseline train side by side, one core each: on a small CPU two
        # torch threads in one process fight over the cores the other process needs.
        if self.args.jobs >= 2:
            with ThreadPoolExecutor(max_workers=2) as pool:
                lanes = [pool.submit(self.train_classifier, 1), pool.submit(self.depth_baseline, 1)]
                for lane in lanes:
                    lane.result()
        else:
            self.train_classifier(1)
            self.depth_baseline(1)
        self.benchmark()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="lerobot-crash demo",
        description="Collect crashes, train the crash classifier and the depth baseline, fly the benchmark and "
                    "print Table 1, all under one folder.")
    parser.add_argument("--out", default="outputs/demo", help="output folder (default outputs/demo)")
    parser.add_argument("--crashes", type=int, default=1000, help="crashes to collect in the training worlds")
    # 4000 steps on one core take about as long as recording and training the depth baseline on the other.
    parser.add_argument("--classifier-steps", type=int, default=4000, help="lerobot-train steps of the classifier")
    parser.add_argument("--depth-frames", type=int, default=3000, help="RGB-D pairs for the depth baseline")
    parser.add_argument("--depth-steps", type=int, default=1500, help="lerobot-train steps of the depth network")
    parser.add_argument("--episodes", type=int, default=5, help="benchmark runs per world (the paper's 5)")
    parser.add_argument("--battery-s", type=float, default=300.0, help="benchmark battery, s (the paper's 5 min)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel workers / eval jobs")
    parser.add_argument("--fresh", action="store_true", help="delete --out first and run every stage")
    args = parser.parse_args(argv)
    for name in ("crashes", "classifier_steps", "depth_frames", "depth_steps", "episodes", "jobs"):
        if getattr(args, name) <= 0:
            parser.error(f"--{name.replace('_', '-')} must be positive, got {getattr(args, name)}")
    if args.battery_s <= 0:
        parser.error(f"--battery-s must be positive, got {args.battery_s}")
    out = Path(args.out)
    if args.fresh and out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)
    demo = Demo(args)
    try:
        demo.run()
    except RuntimeError as exc:
        print(f"[demo] stopped: {exc}", file=sys.stderr)
        print("[demo] run the same command again to continue from the stage that failed", file=sys.stderr)
        return 1
    total = time.monotonic() - demo.started
    (out / "demo_timings.json").write_text(json.dumps({"stages_s": demo.timings, "total_s": round(total, 1)}, indent=2))
    print((demo.benchmark_dir / "table.md").read_text())
    print(f"[demo] done in {total / 60:.1f} min; everything is under {out}: crash_dataset/, depth_dataset/, "
          "train/ (checkpoints), benchmark/ (table.md, table.json, figure6_*.png), logs/")
    return 0


def _complete(dataset: Path) -> bool:
    """Whether a dataset's recording finished (finalize() writes the episodes' metadata)."""
    return (dataset / "meta" / "info.json").exists() and any((dataset / "meta" / "episodes").glob("*/*.parquet"))


if __name__ == "__main__":
    sys.exit(main())
