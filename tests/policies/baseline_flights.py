"""Small worlds built for the baseline tests, and flying a policy in them the way lerobot-eval does
(LeRobot's own `eval_policy` over crash_indoor's vector env)."""

from __future__ import annotations

import json
from pathlib import Path

from lerobot.policies.factory import make_pre_post_processors
from lerobot.scripts.lerobot_eval import eval_policy

from lerobot_crash.envs.configs import CrashIndoorEnvConfig
from lerobot_crash.envs.sim.floorplan import FloorPlan, Obstacle, StartPose, Wall, dumps


def write_plan(folder: Path, name: str, walls, poses, obstacles=()) -> str:
    """A floor-plan file of closed walls (and obstacles) with the given five start poses (x, y, yaw deg)."""
    plan = FloorPlan(name=name, walls=tuple(Wall(points, closed=True) for points in walls),
                     obstacles=tuple(obstacles),
                     start_poses=tuple(StartPose((x, y), yaw) for x, y, yaw in poses))
    path = Path(folder) / f"{name}.yaml"
    path.write_text(dumps(plan))
    return str(path)


def room_and_corridor(folder: Path) -> str:
    """A 4 m x 4 m room (x 0-4) with a 1.6 m wide corridor leaving it east to x = 18; every start
    pose at the room's centre, facing its north wall."""
    outline = ((0, -2), (4, -2), (4, -0.8), (18, -0.8), (18, 0.8), (4, 0.8), (4, 2), (0, 2))
    return write_plan(folder, "room_and_corridor", [outline], [(2.0, 0.0, 90.0)] * 5)


def ring(folder: Path) -> str:
    """A 12 m x 12 m hall around a 6 m x 6 m block: a 3 m wide ring corridor."""
    return write_plan(folder, "ring", [((-6, -6), (6, -6), (6, 6), (-6, 6)), ((-3, -3), (3, -3), (3, 3), (-3, 3))],
                      [(-4.5, -4.5, 0.0), (4.5, -4.5, 90.0), (4.5, 4.5, 180.0), (-4.5, 4.5, -90.0), (0.0, -4.5, 0.0)])


def pillar_in_corridor(folder: Path) -> str:
    """A 3 m wide, 20 m long corridor with a pillar in its middle at x = 8."""
    return write_plan(folder, "pillar_corridor", [((0, -1.5), (20, -1.5), (20, 1.5), (0, 1.5))],
                      [(2.0, 0.0, 0.0)] * 5, obstacles=[Obstacle("pillar", (8.0, 0.0))])


def fly(policy, world: str, tmp_path: Path, episodes: int = 1, battery_s: float = 30.0) -> tuple[dict, list[dict]]:
    """Fly `policy` through lerobot-eval's `eval_policy` (seeds 1000..: start poses 0..); returns its
    info and the env's flight record of every run."""
    flights = Path(tmp_path) / "flights"
    env_config = CrashIndoorEnvConfig(task=world, battery_s=battery_s, trajectory_dir=str(flights))
    vec = env_config.create_envs(n_envs=episodes)["crash_indoor"][0]
    preprocessor, postprocessor = make_pre_post_processors(policy.config)
    env_preprocessor, env_postprocessor = env_config.get_env_processors()
    try:
        info = eval_policy(vec, policy, env_preprocessor, env_postprocessor, preprocessor, postprocessor,
                           n_episodes=episodes, start_seed=1000)
    finally:
        vec.close()
    records = [json.loads(p.read_text()) for p in sorted(flights.glob("*.json"))]
    return info, records
