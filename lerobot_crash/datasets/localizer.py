"""Where the drone is, relative to where it took off: what Algorithm 1 needs to return to its start.

The paper tracked the position error with PTAM. The default here is dead-reckoning from the drone's
own odometry (its body-frame velocity estimate and heading in ``observation.state``), which drifts
like the AR.Drone's does; anything that knows the pose better (PTAM, SLAM, motion capture) plugs in
through the same two methods.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

import numpy as np

from lerobot_crash.datasets.features import STATE_INDEX


class Localizer(Protocol):
    def reset(self, state: np.ndarray) -> None:
        """Make the drone's current pose the origin (the take-off location)."""

    def update(self, state: np.ndarray, dt: float) -> tuple[float, float, float]:
        """Take one observation.state, ``dt`` seconds after the last; return (x, y, yaw): metres from
        the origin and heading (rad), in the localizer's own fixed frame."""


class DeadReckoning:
    """Integrates the body-frame velocity estimate, turned by the drone's heading estimate."""

    def __init__(self) -> None:
        self._x = self._y = 0.0

    def reset(self, state: np.ndarray) -> None:
        self._x = self._y = 0.0

    def update(self, state: np.ndarray, dt: float) -> tuple[float, float, float]:
        yaw = float(state[STATE_INDEX["yaw.pos"]])
        vx, vy = float(state[STATE_INDEX["x.vel"]]), float(state[STATE_INDEX["y.vel"]])
        self._x += (math.cos(yaw) * vx - math.sin(yaw) * vy) * dt
        self._y += (math.sin(yaw) * vx + math.cos(yaw) * vy) * dt
        return self._x, self._y, yaw


class ExternalPose:
    """A pose from outside the drone (motion capture, SLAM, or the simulator's ground truth): a
    callable returning (x, y, yaw) in any fixed frame; reported relative to the pose at ``reset``."""

    def __init__(self, pose: Callable[[], tuple[float, float, float]]):
        self._pose = pose
        self._origin = (0.0, 0.0)

    def reset(self, state: np.ndarray) -> None:
        x, y, _ = self._pose()
        self._origin = (x, y)

    def update(self, state: np.ndarray, dt: float) -> tuple[float, float, float]:
        x, y, yaw = self._pose()
        return x - self._origin[0], y - self._origin[1], yaw
