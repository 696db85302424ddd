"""Path planning on a floor plan: a clearance grid and shortest paths that keep away from walls.

The floor plan is rasterised into square cells; each cell holds its clearance, the exact distance (m)
from the cell centre to the nearest wall, glass pane or obstacle footprint. Paths run through cells
whose clearance lets the drone's hull pass, and cost more the closer they come to anything, so they
keep to the middle of corridors and doorways.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from lerobot_crash.envs.sim.floorplan import FloorPlan

# The 8 grid neighbours (di, dj) and their step lengths in cells.
_NEIGHBOURS = tuple((di, dj, math.hypot(di, dj)) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj)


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


class ClearanceMap:
    """A floor plan as a grid of clearances (m), with shortest paths through it.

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
        # The grid's edge is as good as a wall: a path never leaves the plan.
        self.clearance[[0, -1], :] = 0.0
        self.clearance[:, [0, -1]] = 0.0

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

    def costs_from(self, start: tuple[int, int], min_clearance_m: float, preferred_clearance_m: float):
        """Dijkstra from ``start`` over the cells with at least ``min_clearance_m``.

        A step costs its length (m) times ``1 + (preferred - clearance) / preferred`` where the
        clearance is below ``preferred_clearance_m``, so paths keep away from walls where they can.
        Returns (cost (m-equivalent, inf where unreachable), predecessor flat index (-1 for none)).
        """
        h, w = self.shape
        free = self.clearance >= min_clearance_m
        penalty = 1.0 + np.clip(preferred_clearance_m - self.clearance, 0.0, None) / preferred_clearance_m
        free_flat, penalty_flat = free.ravel(), penalty.ravel()
        cost = np.full(h * w, np.inf)
        previous = np.full(h * w, -1, dtype=np.int64)
        s = start[0] * w + start[1]
        cost[s] = 0.0
        heap = [(0.0, s)]
        r = self.resolution_m
        while heap:
            c, u = heapq.heappop(heap)
            if c > cost[u]:
                continue
            ui, uj = divmod(u, w)
            for di, dj, length in _NEIGHBOURS:
                vi, vj = ui + di, uj + dj
                if not (0 <= vi < h and 0 <= vj < w):
                    continue
                v = vi * w + vj
                if not free_flat[v]:
                    continue
                nc = c + length * r * 0.5 * (penalty_flat[u] + penalty_flat[v])
                if nc < cost[v]:
                    cost[v] = nc
                    previous[v] = u
                    heapq.heappush(heap, (nc, v))
        return cost.reshape(self.shape), previous

    def path_to(self, previous: np.ndarray, goal: tuple[int, int]) -> np.ndarray:
        """(N, 2) points (m) from the Dijkstra start to ``goal``, following ``previous``."""
        w = self.shape[1]
        cells = []
        v = goal[0] * w + goal[1]
        while v >= 0:
            cells.append(divmod(int(v), w))
            v = previous[v]
        return np.array([self.point(c) for c in reversed(cells)])
