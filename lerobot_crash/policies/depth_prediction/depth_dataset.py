"""The depth baseline's training data: RGB-D pairs from the training worlds, as a LeRobotDataset.

A depth network like the paper's (Eigen et al.) learns from a depth sensor's frames, and those
sensors see through glass. So the labels here are the simulator's metric depth with glass panes
transparent to it (`sensor_depth`), at half the RGB resolution. Each frame comes from the drone hovering at
a random place and heading in a training world's free space (at least 0.3 m from everything, reachable
from the world's start poses); one episode holds one world's frames.

    python -m lerobot_crash.policies.depth_prediction.depth_dataset --out outputs/depth --frames 3000

Features: `observation.images.front` (RGB, PNG), `observation.images.front_depth` (LeRobot's
depth-map camera, `info.is_depth_map`, float32 metres stored as lossless TIFF; LeRobot hands it
back in millimetres by default), `action` (the hover command, zeros: LeRobot's training needs one).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from lerobot_crash.envs.sim import ACTION_NAMES, TRAINING_WORLDS, SimConfig, Simulator, StartPose, load_world
from lerobot_crash.envs.sim.clearance import ClearanceGrid

from .configuration_depth_prediction import DEPTH_KEY

IMAGE_KEY = "observation.images.front"
# Frames are independent samples; the rate only labels the episodes' timestamps.
FPS = 10
# Free space a sampled place keeps (m): the hull's half-width, so the camera may be close to a wall.
MIN_CLEARANCE_M = 0.3


def depth_features(image_size: tuple[int, int]) -> dict:
    height, width = image_size
    return {
        IMAGE_KEY: {"dtype": "image", "shape": (height, width, 3), "names": ["height", "width", "channels"]},
        DEPTH_KEY: {"dtype": "image", "shape": (height // 2, width // 2, 1), "names": ["height", "width", "channels"],
                    "info": {"is_depth_map": True}},
        "action": {"dtype": "float32", "shape": (len(ACTION_NAMES),), "names": list(ACTION_NAMES)},
    }


def half_resolution_nearest(depth: np.ndarray) -> np.ndarray:
    """(H, W) -> (H/2, W/2, 1): the nearest depth of each 2 x 2 block (what a drone must not hit)."""
    h, w = depth.shape[0] // 2 * 2, depth.shape[1] // 2 * 2
    blocks = depth[:h, :w].reshape(h // 2, 2, w // 2, 2)
    return blocks.min(axis=(1, 3))[..., None].astype(np.float32)


def sensor_depth(sim: Simulator) -> np.ndarray:
    """(H, W) metric depth (m) of the front camera as a structured-light or stereo sensor reads it:
    straight through glass panes (the scene's `glass:*` geoms are hidden while it is rendered)."""
    panes = [i for i in range(sim.model.ngeom) if sim.model.geom(i).name.startswith("glass:")]
    colours = sim.model.geom_rgba[panes].copy()
    sim.model.geom_rgba[panes, 3] = 0.0  # MuJoCo draws no geom whose alpha is 0
    try:
        return sim.render_depth()
    finally:
        sim.model.geom_rgba[panes] = colours


def free_places(plan, rng: np.random.Generator, n: int) -> list[StartPose]:
    """n random places and headings in the plan's free space, reachable from its start poses."""
    places = ClearanceGrid(plan).random_places(rng, n, MIN_CLEARANCE_M, passage_clearance_m=MIN_CLEARANCE_M)
    return [StartPose((float(x), float(y)), float(rng.uniform(-180.0, 180.0))) for x, y in places]


def record_depth_dataset(
    root: str | Path,
    *,
    frames: int = 3000,
    worlds: Sequence[str] = TRAINING_WORLDS,
    image_size: tuple[int, int] = (72, 128),
    repo_id: str = "local/crash_depth",
    seed: int = 0,
    progress=print,
):
    """Write `frames` RGB-D pairs, spread evenly over `worlds`, as a LeRobotDataset at `root`."""
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    root = Path(root)
    if root.exists():
        raise FileExistsError(f"{root} exists; choose a new --out folder (nothing was written)")
    if frames < len(worlds):
        raise ValueError(f"{frames} frames cannot cover {len(worlds)} worlds; ask for at least {len(worlds)}")
    rng = np.random.default_rng(seed)
    dataset = LeRobotDataset.create(repo_id, FPS, depth_features(image_size), root=root, robot_type="ardrone",
                                    use_videos=False)
    height, width = image_size
    started = time.monotonic()
    hover = np.zeros(len(ACTION_NAMES), dtype=np.float32)
    for k, world in enumerate(worlds):
        plan = load_world(world)
        n = frames // len(worlds) + (1 if k < frames % len(worlds) else 0)
        sim = Simulator(plan, SimConfig(image_width=width, image_height=height, seed=seed))
        try:
            for place in free_places(plan, rng, n):
                sim.reset(place, airborne=True)
                dataset.add_frame({IMAGE_KEY: sim.render(), DEPTH_KEY: half_resolution_nearest(sensor_depth(sim)),
                                   "action": hover, "task": plan.name})
        finally:
            sim.close()
        dataset.save_episode()
        progress(f"[depth dataset] {world}: {n} frames ({k + 1}/{len(worlds)} worlds, "
                 f"{time.monotonic() - started:.0f} s)")
    dataset.finalize()
    return dataset


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lerobot_crash.policies.depth_prediction.depth_dataset",
        description="Record RGB-D pairs from the training worlds for the depth baseline (lerobot-train "
                    "--policy.type=depth_prediction --dataset.root=OUT).")
    parser.add_argument("--out", required=True, help="dataset folder to create (must not exist)")
    parser.add_argument("--frames", type=int, default=3000, help="RGB-D pairs in all (default 3000)")
    parser.add_argument("--worlds", nargs="+", default=list(TRAINING_WORLDS),
                        help="worlds to sample (default: the 20 training worlds)")
    parser.add_argument("--repo-id", default="local/crash_depth", help="the dataset's repo id")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.frames <= 0:
        parser.error(f"--frames must be positive, got {args.frames}")
    try:
        dataset = record_depth_dataset(args.out, frames=args.frames, worlds=args.worlds, repo_id=args.repo_id,
                                       seed=args.seed)
    except (FileExistsError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {dataset.meta.total_frames} frames in {dataset.meta.total_episodes} episodes to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
