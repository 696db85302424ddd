"""Writes docs/worlds.png: for each test world, what the drone's camera sees from start pose 0 and
the floor plan with its five start poses.

    .venv/bin/python scripts/world_contact_sheet.py [--out docs/worlds.png]
"""

import argparse

import numpy as np
from matplotlib.figure import Figure

from lerobot_crash.envs.sim import TEST_WORLDS, SimConfig, Simulator, load_world
from lerobot_crash.plotting import draw_floorplan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/worlds.png")
    args = parser.parse_args()
    fig = Figure(figsize=(13, 3.2 * len(TEST_WORLDS)))
    for row, name in enumerate(TEST_WORLDS):
        plan = load_world(name)
        sim = Simulator(plan, SimConfig(image_width=640, image_height=360))
        sim.reset(0)
        view = fig.add_subplot(len(TEST_WORLDS), 2, 2 * row + 1)
        view.imshow(np.asarray(sim.render()))
        view.set_title(f"{name}: camera at start pose 0", fontsize=10)
        view.axis("off")
        sim.close()
        draw_floorplan(plan, ax=fig.add_subplot(len(TEST_WORLDS), 2, 2 * row + 2))
    fig.tight_layout()
    fig.savefig(args.out, dpi=80)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
