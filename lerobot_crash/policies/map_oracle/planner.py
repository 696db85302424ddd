"""Path planning on a floor plan: shortest paths through its clearance grid that keep away from walls.

Paths run through cells whose clearance (`lerobot_crash.envs.sim.clearance`) lets the drone's hull
pass, and cost more the closer they come to anything, so they keep to the middle of corridors and
doorways.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from lerobot_crash.envs.sim.clearance import ClearanceGrid

# The 8 grid neighbours (di, dj) and their step lengths in cells.
_NEIGHBOURS = tuple((di, dj, math.hypot(di, dj)) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj)


class ClearanceMap(ClearanceGrid):
    """The clearance grid with shortest paths through it."""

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
