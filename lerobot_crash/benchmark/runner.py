"""One `lerobot-eval` per method and world, run in parallel, and what each one left behind."""

from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from lerobot_crash.benchmark.methods import Method

# lerobot-eval seeds its runs from --seed upward; crash_indoor flies start pose seed % 5, so runs
# 0-4 are start poses 0-4.
FIRST_SEED = 1000


@dataclass(frozen=True)
class EvalJob:
    method: Method
    world: str  # a world name or a floor-plan file
    world_name: str  # the plan's own name, used for folders and in the table
    policy_path: Path
    out: Path  # the benchmark's folder

    @property
    def eval_dir(self) -> Path:
        return self.out / "eval" / self.method.policy_type / self.world_name

    @property
    def flights_dir(self) -> Path:
        return self.out / "flights" / self.method.policy_type / self.world_name

    @property
    def log_path(self) -> Path:
        return self.eval_dir / "lerobot_eval.log"


@dataclass(frozen=True)
class Run:
    """One flight, as lerobot-eval scored it and as the env recorded it."""

    seed: int
    start_pose: int
    distance_m: float  # lerobot-eval's sum of rewards
    flight_time_s: float
    end_reason: str
    collision_surface: str
    xy: list

    def as_dict(self, with_path: bool = False) -> dict:
        out = {"seed": self.seed, "start_pose": self.start_pose, "distance_m": round(self.distance_m, 2),
               "flight_time_s": round(self.flight_time_s, 2), "end_reason": self.end_reason,
               "collision_surface": self.collision_surface}
        return {**out, "xy": self.xy} if with_path else out


def lerobot_eval_command(job: EvalJob, episodes: int, fps: int, battery_s: float) -> list[str]:
    """The lerobot-eval command line that flies one method in one world from its start poses."""
    return [
        _lerobot_eval(),
        f"--policy.path={job.policy_path}",
        "--policy.device=cpu",
        "--env.type=crash_indoor",
        f"--env.task={job.world}",
        f"--env.fps={fps}",
        f"--env.battery_s={battery_s}",
        f"--env.trajectory_dir={job.flights_dir}",
        f"--env.camera={'true' if job.method.looks else 'false'}",
        f"--eval.n_episodes={episodes}",
        f"--eval.batch_size={episodes}",
        # The benchmark runs jobs side by side, one core each: worker processes would only add
        # their start-up and the traffic of every frame.
        "--eval.use_async_envs=false",
        f"--seed={FIRST_SEED}",
        f"--output_dir={job.eval_dir}",
    ]


def _lerobot_eval() -> str:
    """lerobot-eval of this Python's environment (the venv's, also when it is not on PATH)."""
    beside = Path(sys.executable).with_name("lerobot-eval")
    found = str(beside) if beside.exists() else shutil.which("lerobot-eval")
    if found is None:
        raise FileNotFoundError("lerobot-eval not found: install lerobot (pip install 'lerobot[dataset,training]')")
    return found


def run_job(job: EvalJob, episodes: int, fps: int, battery_s: float, threads: int) -> list[Run]:
    """Fly one job through lerobot-eval (its output goes to the job's log) and read its runs."""
    for folder in (job.eval_dir, job.flights_dir):
        if folder.exists():
            shutil.rmtree(folder)
    job.eval_dir.mkdir(parents=True)
    # PASSIVE: idle OpenMP threads sleep instead of spinning on cores the other jobs need.
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "MKL_NUM_THREADS": str(threads), "OMP_WAIT_POLICY": "PASSIVE"}
    command = lerobot_eval_command(job, episodes, fps, battery_s)
    with open(job.log_path, "w") as log:
        # The command first, so that one run can be repeated by hand from its log.
        log.write("$ " + shlex.join(command) + "\n")
        log.flush()
        done = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, env=env)
    if done.returncode != 0:
        tail = job.log_path.read_text(errors="replace").strip().splitlines()[-15:]
        raise RuntimeError(f"lerobot-eval failed (exit {done.returncode}) for {job.method.policy_type} in "
                           f"{job.world}; last lines of {job.log_path}:\n" + "\n".join(tail))
    return read_runs(job, episodes)


def read_runs(job: EvalJob, episodes: int) -> list[Run]:
    """The runs of a finished job: distances from lerobot-eval's eval_info.json, the rest from the
    env's flight records (one JSON per seed)."""
    info = json.loads((job.eval_dir / "eval_info.json").read_text())
    distances = [d for task in info["per_task"] for d in task["metrics"]["sum_rewards"]]
    if len(distances) != episodes:
        raise RuntimeError(f"{job.eval_dir}/eval_info.json holds {len(distances)} runs, expected {episodes}")
    runs = []
    for i, distance in enumerate(distances):
        seed = FIRST_SEED + i
        record_path = job.flights_dir / f"{job.world_name}_seed{seed}.json"
        if not record_path.exists():
            raise RuntimeError(f"no flight record {record_path}: the env did not finish run {i} (seed {seed})")
        record = json.loads(record_path.read_text())
        runs.append(Run(seed=seed, start_pose=record["start_pose"]["index"], distance_m=float(distance),
                        flight_time_s=float(record["flight_time_s"]), end_reason=record["end_reason"],
                        collision_surface=record["collision_surface"], xy=record["xy"]))
    return runs


def run_all(jobs: Sequence[EvalJob], episodes: int, fps: int, battery_s: float, parallel: int,
            progress: Callable[[str], None] = print) -> dict[tuple[str, str], list[Run] | Exception]:
    """Run every job, `parallel` at a time, longest first; returns (method type, world name) -> runs,
    or the exception that stopped that job (the others go on)."""
    results: dict[tuple[str, str], list[Run] | Exception] = {}
    threads = 1 if parallel > 1 else max(1, os.cpu_count() or 1)
    started = time.monotonic()
    with ThreadPoolExecutor(max_workers=parallel) as pool:
        futures = {pool.submit(run_job, job, episodes, fps, battery_s, threads): job for job in jobs}
        for n, future in enumerate(as_completed(futures), start=1):
            job = futures[future]
            key = (job.method.policy_type, job.world_name)
            try:
                runs = future.result()
            except Exception as exc:  # a failed job is reported in the table, the rest still run
                results[key] = exc
                progress(f"[benchmark] {n}/{len(jobs)} FAILED {job.method.policy_type} in {job.world_name}: {exc}")
                continue
            results[key] = runs
            distance = sum(r.distance_m for r in runs) / len(runs)
            flight_time = sum(r.flight_time_s for r in runs) / len(runs)
            progress(f"[benchmark] {n}/{len(jobs)} {job.method.policy_type} in {job.world_name}: "
                     f"{distance:.1f} m, {flight_time:.1f} s on average ({time.monotonic() - started:.0f} s)")
    return results
