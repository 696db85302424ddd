"""A floor plan rasterised into clearances: how far each place is from everything the drone can hit.

Each square cell holds the exact distance (m) from its centre to the nearest wall, glass pane or
obstacle footprint (whatever their height). The map oracle plans through it; data collection uses it
to place the drone at random free places, as the paper does ("the drone is first placed randomly").
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from lerobot_crash.envs.sim.drone import DroneParams
from lerobot_crash.envs.sim.floorplan import FloorPlan

# The AR.Drone hull's half-diagonal (m) plus 1 cm: the clearance that lets it through whichever way it faces.
HULL_CLEARANCE_M = round(math.hypot(*DroneParams().hull_size_m[:2]) / 2 + 0.01, 2)

def _distance_to_segments(points: np.ndarray, segments: list[tuple[np.ndarray, np.ndarray, float]]) -> np.ndarray:
    """(N,) distance from each point to the nearest of the thick segments (a, b, half thickness)."""
    best = np.full(len(points), np.inf)
    for a, b, half in segments:
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        d = np.linalg.norm(points - (a + t[:, None] * ab), axis=1) - half
        np.minimum(best, d, out=best)
    return best


def _distance_to_boxes(points: np.ndarray, plan: FloorPlan) -> np.ndarray:
    """(N,) distance from each point to the nearest obstacle footprint (a rotated rectangle)."""
    best = np.full(len(points), np.inf)
    for obstacle in plan.obstacles:
        yaw = math.radians(obstacle.yaw)
        c, s = math.cos(yaw), math.sin(yaw)
        rel = points - np.asarray(obstacle.at)
        local = np.abs(np.stack([rel[:, 0] * c + rel[:, 1] * s, -rel[:, 0] * s + rel[:, 1] * c], axis=1))
        half = np.asarray(obstacle.footprint) / 2
        outside = np.maximum(local - half, 0.0)
        inside = np.minimum(np.max(local - half, axis=1), 0.0)
        np.minimum(best, np.linalg.norm(outside, axis=1) + inside, out=best)
    return best


class ClearanceGrid:
    """A floor plan as a grid of clearances (m).

    Cell (i, j) covers x in [x0 + i*r, x0 + (i+1)*r) and y likewise, r = ``resolution_m``; the grid
    spans the plan's bounds plus ``margin_m`` and everything beyond it counts as blocked.
    """

    def __init__(self, plan: FloorPlan, resolution_m: float = 0.1, margin_m: float = 0.5):
        if resolution_m <= 0:
            raise ValueError(f"resolution_m must be positive, got {resolution_m}")
        self.plan = plan
        self.resolution_m = resolution_m
        xmin, ymin, xmax, ymax = plan.bounds()
        self.origin = np.array([xmin - margin_m, ymin - margin_m])
        self.shape = (int(math.ceil((xmax - xmin + 2 * margin_m) / resolution_m)),
                      int(math.ceil((ymax - ymin + 2 * margin_m) / resolution_m)))
        ii, jj = np.meshgrid(np.arange(self.shape[0]), np.arange(self.shape[1]), indexing="ij")
        centres = self.origin + (np.stack([ii.ravel(), jj.ravel()], axis=1) + 0.5) * resolution_m
        segments = [(np.asarray(a, float), np.asarray(b, float), thing.thickness / 2)
                    for thing in (*plan.walls, *plan.glass) for a, b in thing.segments()]
        clearance = np.minimum(_distance_to_segments(centres, segments), _distance_to_boxes(centres, plan))
        self.clearance = np.maximum(clearance, 0.0).reshape(self.shape)
        # The grid's edge is as good as a wall: nothing is placed or planned off the plan.
        self.clearance[[0, -1], :] = 0.0
        self.clearance[:, [0, -1]] = 0.0
        self._free_cells: dict[tuple[float, float], np.ndarray] = {}

    def cell(self, xy) -> tuple[int, int]:
        """The cell that holds the point xy (clamped onto the grid)."""
        i, j = np.floor((np.asarray(xy, float)[:2] - self.origin) / self.resolution_m).astype(int)
        return int(np.clip(i, 0, self.shape[0] - 1)), int(np.clip(j, 0, self.shape[1] - 1))

    def point(self, cell: tuple[int, int]) -> np.ndarray:
        """The centre (x, y) of a cell, in metres."""
        return self.origin + (np.asarray(cell, float) + 0.5) * self.resolution_m

    def clearance_at(self, xy) -> float:
        return float(self.clearance[self.cell(xy)])

    def nearest_free(self, xy, min_clearance_m: float) -> tuple[int, int] | None:
        """The cell nearest to xy whose clearance is at least ``min_clearance_m``, or None."""
        free = np.argwhere(self.clearance >= min_clearance_m)
        if len(free) == 0:
            return None
        d = np.linalg.norm(free - np.asarray(self.cell(xy)), axis=1)
        return tuple(int(v) for v in free[int(np.argmin(d))])

    def reachable(self, passage_clearance_m: float) -> np.ndarray:
        """(H, W) bool: the cells a body needing ``passage_clearance_m`` can reach (4-neighbour steps)
        from a start pose's cell: inside the building and not walled off from where flights start."""
        free = self.clearance >= passage_clearance_m
        seen = np.zeros_like(free)
        queue = deque(c for c in (self.cell(p.at) for p in self.plan.start_poses) if free[c])
        for c in queue:
            seen[c] = True
        h, w = self.shape
        while queue:
            i, j = queue.popleft()
            for ni, nj in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
                if 0 <= ni < h and 0 <= nj < w and free[ni, nj] and not seen[ni, nj]:
                    seen[ni, nj] = True
                    queue.append((ni, nj))
        return seen

    def random_places(self, rng: np.random.Generator, n: int, min_clearance_m: float,
                      passage_clearance_m: float = HULL_CLEARANCE_M) -> np.ndarray:
        """(n, 2) uniformly random points (x, y) of the building at least ``min_clearance_m`` from
        everything, among the places the drone can fly to from a start pose (through gaps of
        ``passage_clearance_m``)."""
        key = (min_clearance_m, passage_clearance_m)
        if key not in self._free_cells:
            self._free_cells[key] = np.argwhere(self.reachable(passage_clearance_m) & (self.clearance >= min_clearance_m))
        cells = self._free_cells[key]
        if len(cells) == 0:
            raise ValueError(f"{self.plan.name}: no place inside is {min_clearance_m} m from everything "
                             "(are the start poses inside walls or obstacles?)")
        picks = cells[rng.integers(len(cells), size=n)]
        return self.origin + (picks + 0.5 + rng.uniform(-0.5, 0.5, size=(n, 2))) * self.resolution_m
