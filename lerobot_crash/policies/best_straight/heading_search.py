"""The oracle's choice of direction: the heading from a start pose with the longest straight flight."""

from __future__ import annotations

import math

import numpy as np

from lerobot_crash.envs.sim import Simulator


def free_distance(sim: Simulator, xy, heading_rad: float, hull_width_m: float) -> float:
    """How far (m) the drone's hull can fly straight along a heading before it touches something:
    the shortest of three parallel rays, along its centre line and its two sides."""
    side = np.array([-math.sin(heading_rad), math.cos(heading_rad)]) * hull_width_m / 2
    origin = np.asarray(xy, dtype=float)[:2]
    return min(sim.ray_distance(origin + offset * side, heading_rad)[0] for offset in (-1.0, 0.0, 1.0))


def best_heading(sim: Simulator, xy, step_deg: float = 1.0, hull_width_m: float = 0.45) -> tuple[float, float]:
    """(heading (rad, world frame, in (-pi, pi]), free distance (m)) of the best straight line from xy,
    trying headings ``step_deg`` apart around the circle in the simulator's geometry."""
    best = (0.0, -1.0)
    for k in range(int(round(360.0 / step_deg))):
        heading = math.remainder(math.radians(k * step_deg), 2 * math.pi)
        distance = free_distance(sim, xy, heading, hull_width_m)
        if distance > best[1]:
            best = (heading, distance)
    return best
