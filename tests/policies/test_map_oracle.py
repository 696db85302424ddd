"""map_oracle: a planner on the floor plan and the true pose, the privileged upper bound."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from baseline_flights import fly, pillar_in_corridor, ring, write_plan

from lerobot.configs import FeatureType, PolicyFeature

from lerobot_crash.envs.sim import load_world
from lerobot_crash.policies.map_oracle import MapOracleConfig, MapOraclePolicy
from lerobot_crash.policies.map_oracle.planner import ClearanceMap

FEATURES = {
    "observation.images.front": PolicyFeature(FeatureType.VISUAL, (3, 72, 128)),
    "observation.state": PolicyFeature(FeatureType.STATE, (11,)),
    "observation.environment_state": PolicyFeature(FeatureType.ENV, (4,)),
}
ACTION = {"action": PolicyFeature(FeatureType.ACTION, (4,))}


def test_paths_go_around_obstacles_and_keep_their_distance(tmp_path):
    grid = ClearanceMap(load_world(pillar_in_corridor(tmp_path)))
    start, goal = grid.cell((2.0, 0.0)), grid.cell((14.0, 0.0))
    cost, previous = grid.costs_from(start, min_clearance_m=0.4, preferred_clearance_m=1.0)
    path = grid.path_to(previous, goal)
    assert np.allclose(path[0], grid.point(start)) and np.allclose(path[-1], grid.point(goal))
    assert min(grid.clearance_at(p) for p in path) >= 0.4
    beside_pillar = path[np.abs(path[:, 0] - 8.0) < 0.2]
    assert np.all(np.abs(beside_pillar[:, 1]) > 0.6)  # it passes the pillar on one side
    assert np.isinf(cost[grid.cell((8.0, 0.0))])  # inside the pillar: unreachable


def test_it_patrols_the_ring_for_a_whole_battery_without_crashing(tmp_path):
    policy = MapOraclePolicy(MapOracleConfig(device="cpu", input_features=dict(FEATURES), output_features=dict(ACTION)))
    info, [record] = fly(policy, ring(tmp_path), tmp_path, battery_s=45.0)
    assert record["end_reason"] == "battery" and not record["collided"] and record["is_success"]
    assert info["per_episode"][0]["success"]
    xy = np.array(record["xy"])
    # From the south-west corner to the farthest place, the north-east one, around the block.
    assert np.linalg.norm(xy - (4.5, 4.5), axis=1).min() < 1.0
    assert np.all(np.maximum(np.abs(xy[:, 0]), np.abs(xy[:, 1])) > 3.0)  # never in the block
    assert record["distance_m"] > 20.0


def test_with_nowhere_to_go_it_hovers_instead_of_spinning(tmp_path):
    closet = write_plan(tmp_path, "closet", [((-0.8, -0.8), (0.8, -0.8), (0.8, 0.8), (-0.8, 0.8))], [(0.0, 0.0, 0.0)] * 5)
    policy = MapOraclePolicy(MapOracleConfig(device="cpu", input_features=dict(FEATURES), output_features=dict(ACTION)))
    _, [record] = fly(policy, closet, tmp_path, battery_s=20.0)
    assert record["end_reason"] == "battery"  # not a small loop, not a wall
    assert record["distance_m"] < 1.0


def test_it_needs_the_true_pose_and_the_building():
    with pytest.raises(ValueError, match="observation.environment_state"):
        MapOraclePolicy(MapOracleConfig(device="cpu", input_features={
            "observation.state": FEATURES["observation.state"]}, output_features=dict(ACTION)))
    policy = MapOraclePolicy(MapOracleConfig(device="cpu", input_features=dict(FEATURES), output_features=dict(ACTION)))
    with pytest.raises(ValueError, match="needs to know the building"):
        policy.select_action({"observation.environment_state": torch.zeros(1, 4)})
