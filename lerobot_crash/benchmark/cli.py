"""`lerobot-crash benchmark`: every method x every world x five start poses, through lerobot-eval."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

from lerobot_crash.benchmark.methods import BEST_STRAIGHT, DEPTH_PREDICTION, LEARNED, MAP_ORACLE, METHODS, write_baseline_checkpoint
from lerobot_crash.benchmark.report import Cell, write_report
from lerobot_crash.benchmark.runner import EvalJob, run_all
from lerobot_crash.envs.configs import CrashIndoorEnvConfig
from lerobot_crash.envs.sim import TEST_WORLDS, FloorPlanError, load_world

# Jobs start longest first so that the last ones to finish are short: the oracle flies whole
# batteries, the best straight line a few seconds.
_LONGEST_FIRST = (MAP_ORACLE, LEARNED, DEPTH_PREDICTION, BEST_STRAIGHT)


def _checkpoint(path: str, flag: str) -> Path:
    folder = Path(path)
    if not (folder / "config.json").is_file():
        raise SystemExit(f"error: {flag} {path} is not a LeRobot checkpoint (no config.json); pass the "
                         "pretrained_model folder lerobot-train wrote, e.g. OUT/checkpoints/last/pretrained_model")
    return folder


def best_straight_headings(world: str) -> list[dict]:
    """The oracle heading of the best straight line from each start pose (reported with the table)."""
    from lerobot_crash.envs.sim import Simulator
    from lerobot_crash.policies.best_straight.configuration_best_straight import BestStraightConfig
    from lerobot_crash.policies.best_straight.heading_search import best_heading

    defaults = BestStraightConfig.__dataclass_fields__
    plan = load_world(world)
    sim = Simulator(plan)
    try:
        out = []
        for i, pose in enumerate(plan.start_poses):
            heading, distance = best_heading(sim, pose.at, defaults["heading_step_deg"].default,
                                             defaults["hull_width_m"].default)
            out.append({"start_pose": i, "heading_deg": round(math.degrees(heading), 1),
                        "free_distance_m": round(distance, 2)})
        return out
    finally:
        sim.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="lerobot-crash benchmark",
        description="The paper's Table 1 and Figure 6: best straight line, depth prediction, the learned "
                    "policy and the map oracle, flown by lerobot-eval in every world from its five start poses.")
    parser.add_argument("--policy", required=True, help="the learned policy's checkpoint (crash_classifier "
                        "pretrained_model folder)")
    parser.add_argument("--depth-policy", help="the depth baseline's checkpoint (depth_prediction "
                        "pretrained_model folder); without it the depth row is left out")
    parser.add_argument("--out", required=True, help="output folder: table.md, table.json, figure6_*.png, "
                        "eval/ (lerobot-eval outputs and logs), flights/ (every run's path)")
    parser.add_argument("--worlds", nargs="*", default=list(TEST_WORLDS), help="built-in worlds to fly "
                        "(default: the six test worlds; none with --world-file alone)")
    parser.add_argument("--world-file", action="append", default=[], metavar="FILE",
                        help="a floor-plan file to fly as an extra world (repeatable)")
    parser.add_argument("--methods", nargs="+", choices=[m.policy_type for m in METHODS],
                        default=[m.policy_type for m in METHODS], help="methods to fly (default: all)")
    parser.add_argument("--episodes", type=int, default=5, help="runs per world, seeds 1000.. = start poses "
                        "0-4 in turn (default 5, the paper's)")
    parser.add_argument("--fps", type=int, default=10, help="control rate, Hz (default 10)")
    parser.add_argument("--battery-s", type=float, default=300.0, help="flight time of one battery, s "
                        "(default 300, the AR.Drone's 5 minutes)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="lerobot-eval processes at "
                        "once (default: one per CPU core)")
    args = parser.parse_args(argv)
    for name in ("episodes", "fps", "jobs"):
        if getattr(args, name) <= 0:
            parser.error(f"--{name} must be positive, got {getattr(args, name)}")
    if args.battery_s <= 0:
        parser.error(f"--battery-s must be positive, got {args.battery_s}")

    # world name -> what crash_indoor's --env.task gets for it (the name, or the file's path).
    sources: dict[str, str] = {}
    try:
        for world in args.worlds:
            sources[load_world(world).name] = world
        for file in args.world_file:
            name = load_world(file).name
            if name in sources:
                parser.error(f"--world-file {file}: its world is named {name!r}, like another world here; "
                             "rename it (the `name:` field)")
            sources[name] = str(Path(file).resolve())
    except FloorPlanError as exc:
        parser.error(str(exc))
    worlds = list(sources)
    if not worlds:
        parser.error("no world to fly: give --worlds and/or --world-file")
    methods = [m for m in METHODS if m.policy_type in args.methods]
    if DEPTH_PREDICTION in methods and not args.depth_policy:
        print("[benchmark] no --depth-policy: the depth prediction row is left out", file=sys.stderr)
        methods.remove(DEPTH_PREDICTION)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    checkpoints = {LEARNED.policy_type: _checkpoint(args.policy, "--policy")}
    if args.depth_policy:
        checkpoints[DEPTH_PREDICTION.policy_type] = _checkpoint(args.depth_policy, "--depth-policy")
    for method in methods:
        if not method.trained:
            checkpoints[method.policy_type] = write_baseline_checkpoint(
                method, out / "policies" / method.policy_type, args.fps)

    jobs = [EvalJob(m, sources[w], w, checkpoints[m.policy_type], out)
            for m in _LONGEST_FIRST if m in methods for w in worlds]
    parallel = min(args.jobs, len(jobs))
    print(f"[benchmark] {len(methods)} methods x {len(worlds)} worlds x {args.episodes} runs at {args.fps} Hz, "
          f"{args.battery_s:g} s battery: {len(jobs)} lerobot-eval jobs, {parallel} at a time", flush=True)
    started = time.monotonic()
    results = run_all(jobs, args.episodes, args.fps, args.battery_s, parallel,
                      progress=lambda line: print(line, flush=True))
    cells = {key: Cell(error=str(value)) if isinstance(value, Exception) else Cell(tuple(value))
             for key, value in results.items()}
    headings = ({w: best_straight_headings(sources[w]) for w in worlds} if BEST_STRAIGHT in methods else {})
    env = CrashIndoorEnvConfig()
    protocol = {
        "description": (f"{args.episodes} runs per world from start poses 0-4 (lerobot-eval seeds 1000+), "
                        f"{args.fps} Hz control, {args.battery_s:g} s battery; a run ends on a collision, a small "
                        f"loop (a {env.loop_turn_deg:g} deg turn without leaving a {env.loop_radius_m:g} m disc "
                        f"within {env.loop_window_s:g} s) or the battery."),
        "episodes": args.episodes, "fps": args.fps, "battery_s": args.battery_s,
        "world_sources": sources,
        "checkpoints": {k: str(v) for k, v in checkpoints.items()},
        "wall_time_s": round(time.monotonic() - started, 1),
    }
    md_path, json_path, figures = write_report(out, methods, worlds, cells, protocol, headings)
    print(md_path.read_text())
    print(f"[benchmark] wrote {md_path}, {json_path} and {len(figures)} maps ({out}/figure6_*.png) in "
          f"{time.monotonic() - started:.0f} s")
    failed = [key for key, cell in cells.items() if cell.error]
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
