"""Simulator speed on one core: physics steps/s, rendered frames/s, and rendered control steps/s as
a real-time factor at the dataset frame rate. Each number is the median of several repeats.

    .venv/bin/python benchmarks/bench_sim.py [--world hallway_with_chairs] [--fps 10] [--repeats 5]
"""

import argparse
import os
import statistics
import time

from lerobot_crash.envs.sim import SimConfig, Simulator, load_world


def rate(fn, n: int, repeats: int) -> float:
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(n):
            fn()
        rates.append(n / (time.perf_counter() - t))
    return statistics.median(rates)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="nsh_entrance", help="world to fly in (default: the most cluttered)")
    parser.add_argument("--fps", type=int, default=10, help="control / dataset frame rate (Hz)")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core, as the target says
    plan = load_world(args.world)
    small = Simulator(plan)
    small.reset(0)
    large = Simulator(plan, SimConfig(image_width=640, image_height=360))
    large.reset(0)
    dt = small.config.physics_dt
    physics = rate(lambda: small.step([0.2, 0, 0, 0.1], dt), 2000, args.repeats)
    frames_small = rate(small.render, 300, args.repeats)
    frames_large = rate(large.render, 100, args.repeats)

    def control_step() -> None:
        small.step([0.2, 0, 0, 0.1], 1 / args.fps)
        small.render()

    small.reset(0)
    control = rate(control_step, 100, args.repeats)
    w, h = small.config.image_width, small.config.image_height
    print(f"world {args.world}, one core, median of {args.repeats}")
    print(f"physics steps/s ({1 / dt:.0f} Hz physics):        {physics:9.0f}  ({physics * dt:.1f}x real time)")
    print(f"rendered frames/s at {w}x{h}:              {frames_small:9.0f}")
    print(f"rendered frames/s at 640x360:             {frames_large:9.0f}")
    print(f"control steps/s with rendering at {w}x{h}: {control:9.0f}  ({control / args.fps:.1f}x real time at {args.fps} fps)")


if __name__ == "__main__":
    main()
