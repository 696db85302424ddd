"""The map oracle: shortest paths on the floor plan, followed by pure pursuit on the true pose."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch
from torch import Tensor

from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import OBS_ENV_STATE

from lerobot_crash.envs.sim import DroneParams, load_world

from .configuration_map_oracle import MapOracleConfig
from .planner import ClearanceMap


def tasks_of(batch: dict[str, Any], n: int, policy: str) -> list[str]:
    """The world of each drone in the batch: LeRobot's rollout passes the env's task, which for
    crash_indoor names the building (a world name or a floor-plan file)."""
    task = batch.get("task")
    if task is None:
        raise ValueError(f"{policy} needs to know the building: the batch has no 'task' (crash_indoor's task is "
                         "the world name); evaluate it with lerobot-eval --env.type=crash_indoor")
    tasks = [task] * n if isinstance(task, str) else list(task)
    if len(tasks) != n:
        raise ValueError(f"{policy}: {len(tasks)} tasks for a batch of {n} drones")
    return tasks


def true_poses(batch: dict[str, Any], policy: str) -> np.ndarray:
    """(B, 4) true x, y, z (m), yaw (rad) from crash_indoor's `observation.environment_state`."""
    if OBS_ENV_STATE not in batch:
        raise ValueError(f"{policy} flies on the true pose ({OBS_ENV_STATE}), which crash_indoor provides; "
                         f"the batch holds {sorted(k for k in batch if k.startswith('observation'))}")
    return batch[OBS_ENV_STATE].detach().to("cpu", torch.float64).numpy().reshape(-1, 4)


@dataclass
class _Route:
    path: np.ndarray  # (N, 2) m
    index: int = 0  # the path point the drone has reached
    hold: bool = False  # nowhere to go: hold path[0]


@dataclass
class _Tracker:
    last_xy: np.ndarray | None = None  # true position at the last step (m)
    last_wanted: np.ndarray = field(default_factory=lambda: np.zeros(2))  # velocity asked for then (m/s, world)
    drift: np.ndarray = field(default_factory=lambda: np.zeros(2))  # learnt odometry offset (m/s, body)


class MapOraclePolicy(PreTrainedPolicy):
    """Patrols the building between far-apart places on paths planned over its floor plan."""

    config_class = MapOracleConfig
    name = "map_oracle"

    def __init__(self, config: MapOracleConfig, **kwargs: Any):
        super().__init__(config)
        config.validate_features()
        self.config = config
        self._maps: dict[str, ClearanceMap] = {}
        self._plans: dict[tuple[str, tuple[int, int]], tuple[np.ndarray, np.ndarray]] = {}
        self._routes: list[_Route | None] = []
        self._trackers: list[_Tracker] = []
        self.max_speed_mps = DroneParams().max_speed

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self) -> None:
        self._routes = []
        self._trackers = []

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        raise NotImplementedError("map_oracle plans on the floor plan; it has nothing to learn (no lerobot-train)")

    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        return self.select_action(batch).unsqueeze(1)

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        poses = true_poses(batch, self.name)
        worlds = tasks_of(batch, len(poses), self.name)
        if len(self._routes) != len(poses):
            self._routes = [None] * len(poses)
            self._trackers = [_Tracker() for _ in poses]
        actions = [self._act(i, world, pose) for i, (world, pose) in enumerate(zip(worlds, poses))]
        return torch.tensor(np.array(actions), dtype=torch.float32)

    def map_of(self, world: str) -> ClearanceMap:
        if world not in self._maps:
            self._maps[world] = ClearanceMap(load_world(world), self.config.grid_resolution_m)
        return self._maps[world]

    def plan(self, world: str, xy: np.ndarray) -> np.ndarray | None:
        """Path (m) from xy to the reachable place farthest from it, or None if there is no place to go."""
        grid = self.map_of(world)
        c = self.config
        start = grid.cell(xy)
        if grid.clearance[start] < c.min_clearance_m:
            start = grid.nearest_free(xy, c.min_clearance_m)
            if start is None:
                return None
        key = (world, start)
        if key not in self._plans:
            self._plans[key] = grid.costs_from(start, c.min_clearance_m, c.preferred_clearance_m)
        cost, previous = self._plans[key]
        # Goals lie well inside the free space (not in a corner by two walls): among the reachable
        # places as clear as the building allows, the farthest.
        reachable = np.isfinite(cost)
        roomy = grid.clearance >= min(c.preferred_clearance_m, 0.8 * float(grid.clearance[reachable].max()))
        goal = np.unravel_index(int(np.argmax(np.where(reachable & roomy, cost, -1.0))), cost.shape)
        if np.linalg.norm(grid.point(goal) - xy) < 2 * c.goal_tolerance_m:
            return None  # nowhere to go: hover rather than turn on the spot
        return np.vstack([xy[None], grid.path_to(previous, goal)])

    def _act(self, i: int, world: str, pose: np.ndarray) -> np.ndarray:
        c = self.config
        xy, yaw = pose[:2], float(pose[3])
        route = self._routes[i]
        if route is not None and not route.hold:
            ahead = np.linalg.norm(route.path[route.index:] - xy, axis=1)
            nearest = int(np.argmin(ahead[: max(2, int(3.0 / c.grid_resolution_m))]))
            off_path = ahead[nearest] > c.replan_distance_m
            at_goal = np.linalg.norm(route.path[-1] - xy) < c.goal_tolerance_m
            if off_path or at_goal:
                route = None
            else:
                route.index += nearest
        if route is None:
            path = self.plan(world, xy)
            # Nowhere to go: hold this place (turning on the spot would be a small loop).
            route = self._routes[i] = _Route(path) if path is not None else _Route(xy[None].copy(), hold=True)
        if route.hold:
            wanted, heading_error = c.cross_track_gain * (route.path[0] - xy), 0.0
        else:
            wanted, heading_error = self._follow(world, route, xy, yaw)
        forward_axis, left_axis = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
        # What the drone's own velocity loop cannot see: its optical-flow odometry drifts (in the
        # body frame, so the offset turns with the drone), and it flies a little off what it is
        # told. Learn that offset from the true motion since the last step.
        tracker = self._trackers[i]
        if tracker.last_xy is not None:
            miss = tracker.last_wanted - (xy - tracker.last_xy) * c.fps
            tracker.drift = np.clip(
                tracker.drift + c.drift_gain * np.array([miss @ forward_axis, miss @ left_axis]) / c.fps,
                -c.max_drift_mps, c.max_drift_mps)
        tracker.last_xy, tracker.last_wanted = xy.copy(), wanted
        forward = wanted @ forward_axis + tracker.drift[0]
        left = wanted @ left_axis + tracker.drift[1]
        return np.clip([forward / self.max_speed_mps, left / self.max_speed_mps, 0.0, c.yaw_gain * heading_error],
                       -1.0, 1.0)

    def _follow(self, world: str, route: _Route, xy: np.ndarray, yaw: float) -> tuple[np.ndarray, float]:
        """The world-frame velocity (m/s) that flies along the route and back onto it, and the
        heading error (rad) to the route's direction."""
        c = self.config
        path, k = route.path, route.index
        grid = self.map_of(world)
        # Slow down where the next 2 m of path are tight: a narrow gap needs the drone on the path,
        # and it answers a command in about half a second.
        upcoming = path[k: k + max(2, int(2.0 / c.grid_resolution_m))]
        tightest = min(grid.clearance_at(p) for p in upcoming)
        room = float(np.clip((tightest - c.min_clearance_m) / (c.preferred_clearance_m - c.min_clearance_m),
                             0.25, 1.0))
        # The carrot: the path point lookahead_m further along the path than the drone's place on it.
        carrot = path[min(len(path) - 1, k + max(1, int(round(c.lookahead_m / c.grid_resolution_m))))]
        along = carrot - path[k]
        along = along / max(float(np.linalg.norm(along)), 1e-9)
        heading_error = math.remainder(math.atan2(along[1], along[0]) - yaw, 2 * math.pi)
        to_goal = float(np.linalg.norm(path[-1] - xy))
        # The drone can slide sideways: along the path, and back onto it.
        speed = (c.speed * self.max_speed_mps * room * min(1.0, to_goal / c.lookahead_m)
                 * max(0.0, math.cos(heading_error)) ** 2)
        return speed * along + c.cross_track_gain * (path[k] - xy), heading_error
