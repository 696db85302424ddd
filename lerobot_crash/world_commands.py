"""`lerobot-crash worlds` and `lerobot-crash render`: look at the buildings before flying in them."""

from __future__ import annotations

import argparse
import json
import sys

from lerobot_crash.envs.sim.floorplan import FloorPlanError
from lerobot_crash.envs.sim.worlds import load_world, world_names


def worlds_main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="lerobot-crash worlds",
                                     description="List the built-in worlds with their split and size.")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--split", choices=("train", "test"), help="only the worlds of this split")
    args = parser.parse_args(argv)
    rows = []
    for name in world_names(args.split):
        plan = load_world(name)
        xmin, ymin, xmax, ymax = plan.bounds()
        rows.append({"name": name, "split": plan.split, "width_m": round(xmax - xmin, 1),
                     "depth_m": round(ymax - ymin, 1), "obstacles": len(plan.obstacles),
                     "glass_panes": sum(len(g.segments()) for g in plan.glass),
                     "description": plan.description})
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'world':<21}{'split':<7}{'size (m)':>11}{'obstacles':>11}{'glass':>7}  description")
    for r in rows:
        size = f"{r['width_m']:.0f} x {r['depth_m']:.0f}"
        print(f"{r['name']:<21}{r['split']:<7}{size:>11}{r['obstacles']:>11}{r['glass_panes']:>7}  {r['description']}")
    return 0


def render_main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="lerobot-crash render",
                                     description="Save the drone camera's view from a start pose, or the floor plan.")
    parser.add_argument("--world", required=True, help="a built-in world name or a floor-plan file (.yaml)")
    parser.add_argument("--pose", type=int, default=0, help="start pose 0-4 (default 0)")
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--map", action="store_true", help="draw the top-down floor plan with the start poses")
    parser.add_argument("--width", type=int, default=640, help="image width in pixels (default 640)")
    parser.add_argument("--height", type=int, default=360, help="image height in pixels (default 360)")
    args = parser.parse_args(argv)
    try:
        plan = load_world(args.world)
    except FloorPlanError as exc:
        print(f"lerobot-crash render: {exc}", file=sys.stderr)
        return 2
    if not 0 <= args.pose < len(plan.start_poses):
        print(f"lerobot-crash render: --pose must be 0-{len(plan.start_poses) - 1}", file=sys.stderr)
        return 2
    if args.map:
        from lerobot_crash.plotting import save_map

        save_map(plan, args.out)
    else:
        from PIL import Image

        from lerobot_crash.envs.sim.simulator import SimConfig, Simulator

        sim = Simulator(plan, SimConfig(image_width=args.width, image_height=args.height))
        sim.reset(args.pose)
        Image.fromarray(sim.render()).save(args.out)
        sim.close()
    print(f"wrote {args.out}")
    return 0
