"""best_straight: the paper's open-loop straight line in the oracle's best direction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from baseline_flights import fly, room_and_corridor

from lerobot.configs import FeatureType, PolicyFeature
from lerobot.policies.factory import get_policy_class

from lerobot_crash.benchmark.methods import BEST_STRAIGHT, write_baseline_checkpoint
from lerobot_crash.envs.sim import Simulator, load_world
from lerobot_crash.policies.best_straight import BestStraightConfig, BestStraightPolicy
from lerobot_crash.policies.best_straight.heading_search import best_heading, free_distance

FEATURES = {
    "observation.images.front": PolicyFeature(FeatureType.VISUAL, (3, 72, 128)),
    "observation.state": PolicyFeature(FeatureType.STATE, (11,)),
    "observation.environment_state": PolicyFeature(FeatureType.ENV, (4,)),
}
ACTION = {"action": PolicyFeature(FeatureType.ACTION, (4,))}


def make_policy() -> BestStraightPolicy:
    return BestStraightPolicy(BestStraightConfig(device="cpu", input_features=dict(FEATURES), output_features=dict(ACTION)))


def test_the_oracle_heading_is_the_longest_free_line(tmp_path):
    plan = load_world(room_and_corridor(tmp_path))
    sim = Simulator(plan)
    heading, distance = best_heading(sim, (2.0, 0.0))
    # Down the corridor: east, from x = 2 to its end wall at 18 (less half the wall's thickness).
    assert heading == pytest.approx(0.0, abs=math.radians(3))
    assert distance == pytest.approx(15.9, abs=0.2)
    # A heading that clips the corridor's mouth is shorter: the hull's sides count, not just its centre.
    assert free_distance(sim, (2.0, 0.0), math.radians(14), 0.45) < free_distance(sim, (2.0, 0.0), math.radians(14), 0.0)
    sim.close()


def test_it_turns_to_the_best_heading_then_flies_straight_until_it_crashes(tmp_path):
    policy = make_policy()
    info, [record] = fly(policy, room_and_corridor(tmp_path), tmp_path)
    (_, x0, y0, heading, _), = policy.chosen
    assert (x0, y0) == pytest.approx((2.0, 0.0), abs=1e-4)
    assert heading == pytest.approx(0.0, abs=math.radians(3))
    xy = np.array(record["xy"])
    # Into the corridor, eastward, without steering: the run ends on a wall.
    assert xy[-1, 0] > 8.0
    assert record["end_reason"] == "collision" and record["collision_surface"] == "wall"
    assert info["per_episode"][0]["sum_reward"] == pytest.approx(record["distance_m"], rel=1e-4)
    # Straight: after the turn, the path hardly bends (only the gyro's drift curves it).
    moving = xy[np.linalg.norm(xy - xy[0], axis=1) > 0.5]
    directions = np.arctan2(np.diff(moving[:, 1]), np.diff(moving[:, 0]))
    assert np.ptp(directions[5:]) < math.radians(20)


def test_it_needs_the_start_pose_and_says_so():
    with pytest.raises(ValueError, match="observation.environment_state"):
        BestStraightPolicy(BestStraightConfig(device="cpu", input_features={
            "observation.state": FEATURES["observation.state"]}, output_features=dict(ACTION)))
    with pytest.raises(NotImplementedError, match="nothing to learn"):
        make_policy().forward({})


def test_its_checkpoint_loads_like_a_trained_policy(tmp_path):
    path = write_baseline_checkpoint(BEST_STRAIGHT, tmp_path / "best_straight", fps=10)
    loaded = get_policy_class("best_straight").from_pretrained(path)
    assert isinstance(loaded, BestStraightPolicy)
    assert loaded.config.speed == BestStraightConfig.speed
    assert set(loaded.config.input_features) == set(FEATURES)
    assert {p.name for p in path.iterdir()} >= {"config.json", "model.safetensors", "policy_preprocessor.json",
                                               "policy_postprocessor.json"}
