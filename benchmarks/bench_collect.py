"""How fast ``lerobot-crash collect`` makes the crash dataset on this machine.

1. Video encoding, the expensive part of writing: ms per frame to write real trajectories (rendered
   by the simulator at the default 128 x 72) as LeRobot episodes, with LeRobot's default codec (AV1,
   libsvtav1) and with H.264 (libx264).
2. Collection end to end at the default settings over the 20 training worlds, with 1 and 2 worker
   processes: crashes per hour, dataset frames per second, and the projected time for the paper's
   11,500 crashes.

    .venv/bin/python benchmarks/bench_collect.py [--crashes 60]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path


from lerobot_crash.datasets.algorithm1 import Algorithm1
from lerobot_crash.datasets.collect import CollectConfig, collect, fly
from lerobot_crash.datasets.labels import LabelingConfig
from lerobot_crash.datasets.writer import CrashDatasetWriter, quiet_video_logs
from lerobot_crash.envs.sim import SimConfig, Simulator, load_world

PAPER_CRASHES = 11_500


def encoding(folder: Path, trajectories: int = 20) -> None:
    sim = Simulator(load_world("train_01"), SimConfig(seed=0))
    sim.reset(0, airborne=False)
    sim.take_off()
    runs = []
    for trajectory in fly(sim, Algorithm1(seed=0), 10, "train_01"):
        if len(trajectory) >= 20:
            runs.append(trajectory)
        if len(runs) == trajectories:
            break
    frames = sum(len(t) for t in runs)
    labeling = LabelingConfig().info(10, ["train_01"])
    print(f"1. writing {len(runs)} trajectories ({frames} frames, 128 x 72) as LeRobot episodes")
    for vcodec in ("libsvtav1", "h264"):
        start = time.perf_counter()
        writer = CrashDatasetWriter(folder / vcodec, "local/bench", 10, 72, 128, labeling, vcodec)
        for t in runs:
            writer.add(t)
        root = writer.finalize()
        seconds = time.perf_counter() - start
        size = sum(p.stat().st_size for p in (root / "videos").rglob("*.mp4"))
        print(f"   {vcodec:9s}: {1000 * seconds / frames:5.2f} ms/frame in all (encode, parquet, stats, "
              f"metadata), {seconds / len(runs):.2f} s/episode, video {size / frames:6.0f} bytes/frame")


def collection(folder: Path, crashes: int, workers: int) -> None:
    start = time.perf_counter()
    summary = collect(CollectConfig(out=folder / f"workers{workers}", crashes=crashes, workers=workers), progress=False)
    seconds = time.perf_counter() - start
    per_hour = summary["crashes"] / seconds * 3600
    print(f"   {workers} worker{'s' if workers > 1 else ' '}: {summary['crashes']} crashes, {summary['frames']} frames "
          f"in {seconds:5.0f} s = {per_hour:6.0f} crashes/h, {summary['frames'] / seconds:5.1f} frames/s; "
          f"{summary['flight_h'] * 3600 / seconds:4.1f} x real time; "
          f"11,500 crashes in {PAPER_CRASHES / per_hour:5.1f} h")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--crashes", type=int, default=60, help="crashes per collection run (default 60)")
    args = parser.parse_args()
    quiet_video_logs()
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start")
    with tempfile.TemporaryDirectory() as tmp:
        encoding(Path(tmp))
        print(f"2. lerobot-crash collect --crashes {args.crashes} (training worlds, 128 x 72, 10 fps), "
              "start-up and merge included")
        for workers in (1, 2):
            collection(Path(tmp), args.crashes, workers)
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
