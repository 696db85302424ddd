"""The crash_indoor env: the paper's evaluation flight, as lerobot-eval runs it."""

from __future__ import annotations

import json
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from lerobot_crash.envs.configs import CrashIndoorEnvConfig
from lerobot_crash.envs.crash_indoor import GYM_ID, CrashIndoorEnv
from lerobot_crash.envs.sim import FloorPlanError, load_world
from lerobot_crash.envs.sim.floorplan import FloorPlan, Glass, StartPose, Wall, dumps

FORWARD = np.array([1.0, 0.0, 0.0, 0.0], dtype=np.float32)
HOVER = np.zeros(4, dtype=np.float32)
SPIN = np.array([0.0, 0.0, 0.0, 1.0], dtype=np.float32)


def write_plan(tmp_path, name, walls, glass=(), poses=((2.0, 0.0, 0.0),) * 5) -> str:
    plan = FloorPlan(name=name, walls=tuple(Wall(points, closed=True) for points in walls),
                     glass=tuple(Glass(points) for points in glass),
                     start_poses=tuple(StartPose((x, y), yaw) for x, y, yaw in poses))
    path = tmp_path / f"{name}.yaml"
    path.write_text(dumps(plan))
    return str(path)


@pytest.fixture
def corridor(tmp_path) -> str:
    """A 12 m x 2 m closed corridor, all five poses at its west end facing east."""
    return write_plan(tmp_path, "corridor", [((0, -1), (12, -1), (12, 1), (0, 1))])


def fly(env: CrashIndoorEnv, action, seed: int = 0, max_steps: int = 10_000):
    """Fly one constant command until the run ends; (steps, summed reward, terminated, truncated, info)."""
    env.reset(seed=seed)
    total = 0.0
    for step in range(1, max_steps + 1):
        _, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return step, total, terminated, truncated, info
    raise AssertionError(f"the run did not end in {max_steps} steps")


def test_passes_gymnasiums_env_checker(corridor):
    env = CrashIndoorEnv(corridor)
    check_env(env)
    env.close()


def test_gym_id_of_the_config_is_the_registered_one():
    assert CrashIndoorEnvConfig().gym_id == GYM_ID
    env = gym.make(GYM_ID, world="hallway", max_episode_steps=5)
    assert isinstance(env.unwrapped, CrashIndoorEnv)
    env.close()


def test_observation_is_camera_state_and_true_pose_at_the_seeds_start_pose():
    env = CrashIndoorEnv("hallway")
    plan = load_world("hallway")
    for seed in (0, 3, 1004):
        obs, info = env.reset(seed=seed)
        pose = plan.start_poses[seed % 5]
        assert info["start_pose"] == seed % 5
        assert obs["pixels"]["front"].shape == (72, 128, 3) and obs["pixels"]["front"].dtype == np.uint8
        assert obs["agent_pos"].shape == (11,)
        np.testing.assert_allclose(obs["environment_state"][:2], pose.at, atol=1e-4)
        assert obs["environment_state"][3] == pytest.approx(math.radians(pose.yaw), abs=1e-4)
        assert obs["agent_pos"][-1] == pytest.approx(100.0)  # battery.pct
    obs, _ = env.reset(seed=0, options={"pose": 2})
    np.testing.assert_allclose(obs["environment_state"][:2], plan.start_poses[2].at, atol=1e-4)
    assert np.array_equal(env.render(), obs["pixels"]["front"])
    env.close()


def test_reward_sums_to_the_path_length(corridor, tmp_path):
    env = CrashIndoorEnv(corridor, trajectory_dir=str(tmp_path / "flights"))
    env.reset(seed=0)
    start = env.sim.state().position.copy()
    total = 0.0
    for _ in range(20):  # 2 s straight ahead, far from the end wall
        _, reward, terminated, truncated, info = env.step(FORWARD)
        assert reward >= 0.0 and not (terminated or truncated)
        total += reward
    assert total == pytest.approx(info["distance_m"])
    straight_line = float(np.linalg.norm(env.sim.state().position - start))
    assert straight_line > 2.0  # it really flew
    assert total == pytest.approx(straight_line, rel=0.03)
    assert info["flight_time_s"] == pytest.approx(2.0)
    env.close()


def test_a_collision_ends_the_run_with_the_surface(corridor, tmp_path):
    env = CrashIndoorEnv(corridor, trajectory_dir=str(tmp_path))
    steps, total, terminated, truncated, info = fly(env, FORWARD)
    assert terminated and not truncated
    assert info["collided"] and info["collision_surface"] == "wall" and info["end_reason"] == "collision"
    assert not info["is_success"]
    assert 6.0 < total < 10.5  # from x = 2 to the end wall at 12 (or a side wall on the way)
    record = json.loads((tmp_path / "corridor_seed0.json").read_text())
    assert record["end_reason"] == "collision" and record["collision_surface"] == "wall"
    assert record["start_pose"] == {"index": 0, "at": [2.0, 0.0], "yaw_deg": 0.0}
    assert len(record["xy"]) == steps + 1 and record["xy"][0] == [2.0, 0.0]
    assert record["distance_m"] == pytest.approx(total)
    env.close()


def test_glass_is_a_surface_the_drone_hits(tmp_path):
    world = write_plan(tmp_path, "glass_corridor", [((0, -1), (12, -1), (12, 1), (0, 1))], glass=[((5, -1), (5, 1))])
    env = CrashIndoorEnv(world)
    _, total, terminated, _, info = fly(env, FORWARD)
    assert terminated and info["collision_surface"] == "glass"
    assert total < 3.0  # from x = 2 to the pane at 5
    env.close()


def test_the_small_loop_rule_ends_a_policy_that_spins(corridor):
    env = CrashIndoorEnv(corridor)
    steps, _, terminated, truncated, info = fly(env, SPIN)
    assert terminated and not truncated and not info["collided"]
    assert info["end_reason"] == "small_loop"
    # A full turn at 100 deg/s takes 3.6 s (plus the yaw loop's spin-up).
    assert 3.5 <= info["flight_time_s"] <= 6.0
    env.close()


def test_turning_while_flying_on_is_not_a_small_loop(tmp_path):
    """A wide circle (radius ~1.5 m at 1.5 m/s, 60 deg/s) turns through 360 deg but leaves the 1 m disc."""
    world = write_plan(tmp_path, "hall", [((-20, -20), (20, -20), (20, 20), (-20, 20))], poses=((0, 0, 0),) * 5)
    env = CrashIndoorEnv(world, battery_s=15.0)
    _, _, terminated, truncated, info = fly(env, np.array([0.5, 0.0, 0.0, 0.6], dtype=np.float32))
    assert truncated and not terminated and info["end_reason"] == "battery"
    env.close()


def test_the_battery_ends_a_hovering_policy_at_five_minutes(tmp_path):
    """A hovering drone drifts with its odometry; a 400 m hall leaves it room for 5 minutes."""
    world = write_plan(tmp_path, "huge_hall", [((-200, -200), (200, -200), (200, 200), (-200, 200))],
                       poses=((0, 0, 0),) * 5)
    env = CrashIndoorEnv(world, fps=2)  # 0.5 s steps: the same 300 s of physics, fewer frames
    steps, _, terminated, truncated, info = fly(env, HOVER)
    assert truncated and not terminated
    assert steps == 600 and info["flight_time_s"] == pytest.approx(300.0)
    assert info["is_success"] and info["end_reason"] == "battery" and not info["collided"]
    assert env.sim.state().battery_pct == pytest.approx(0.0, abs=1e-6)
    env.close()


def test_lerobot_eval_seeds_fly_the_five_start_poses():
    """lerobot-eval seeds a batch of 5 from --seed (1000) upward: start poses 0-4."""
    config = CrashIndoorEnvConfig(task="hallway", battery_s=1.0)
    vec = config.create_envs(n_envs=5)["crash_indoor"][0]
    obs, _ = vec.reset(seed=list(range(1000, 1005)), options={"lerobot_new_rollout": True})
    plan = load_world("hallway")
    np.testing.assert_allclose(obs["environment_state"][:, :2], [p.at for p in plan.start_poses], atol=1e-4)
    assert list(vec.call("task")) == ["hallway"] * 5
    assert vec.call("_max_episode_steps")[0] == 10
    vec.close()


def test_a_finished_run_stays_finished_in_the_batch(corridor, tmp_path):
    """A drone whose run ended is frozen (LeRobot's FreezeAfterEpisodeEnd): it is not reset into a
    new flight while the others fly on, and its flight record is written once."""
    config = CrashIndoorEnvConfig(task=corridor, battery_s=30.0, trajectory_dir=str(tmp_path / "flights"))
    vec = config.create_envs(n_envs=2)["crash_indoor"][0]
    vec.reset(seed=[0, 1], options={"lerobot_new_rollout": True})
    actions = np.stack([FORWARD, HOVER])
    ended_at = None
    for step in range(60):
        _, reward, terminated, _, info = vec.step(actions)
        if terminated[0] and ended_at is None:
            ended_at, distance = step, info["distance_m"][0]
        elif ended_at is not None:
            assert reward[0] == 0.0 and info["distance_m"][0] == distance
            assert info["flight_time_s"][1] > info["flight_time_s"][0]  # the other one flies on
    assert ended_at is not None
    assert [p.name for p in (tmp_path / "flights").iterdir()] == ["corridor_seed0.json"]
    assert json.loads((tmp_path / "flights" / "corridor_seed0.json").read_text())["distance_m"] == pytest.approx(distance)
    vec.close()


def test_without_the_camera_the_flight_is_the_same_and_the_pixels_black(corridor):
    """For policies that never look: no rendering, and not one difference in the flight."""
    poses = {}
    for camera in (True, False):
        env = CrashIndoorEnv(corridor, camera=camera)
        env.reset(seed=3)
        for k in range(15):
            obs, *_ = env.step(np.array([0.6, 0.0, 0.0, 0.3 * math.sin(k / 3)], dtype=np.float32))
        poses[camera] = obs["environment_state"]
        assert obs["pixels"]["front"].any() == camera
        env.close()
    np.testing.assert_array_equal(poses[True], poses[False])


def test_bad_arguments_say_what_is_wrong():
    with pytest.raises(FloorPlanError, match="unknown world 'atlantis'"):
        CrashIndoorEnv("atlantis")
    with pytest.raises(ValueError, match="fps"):
        CrashIndoorEnv("hallway", fps=0)
    with pytest.raises(ValueError, match="--env.task"):
        CrashIndoorEnvConfig(task="")
    env = CrashIndoorEnv("hallway")
    with pytest.raises(ValueError, match=r"options\['pose'\] must be 0-4"):
        env.reset(options={"pose": 7})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0, 0, 0], dtype=np.float32))
    env.close()
