"""Top-down floor-plan maps: walls, glass, obstacles, start poses, and flights drawn over them.

Drawn with matplotlib's object API (``Figure``, no pyplot), so it works headless and never changes
the caller's backend. Plan coordinates are metres, x to the right and y up (REP-103, seen from above).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from lerobot_crash.envs.sim.floorplan import FloorPlan, Obstacle

WALL_COLOR = "#3a3a3a"
GLASS_COLOR = "#3fa7d6"
START_COLOR = "#d62728"
# Obstacle fill per type, so a chair reads differently from a pillar on the map.
OBSTACLE_COLORS = {
    "chair": "#8c564b",
    "table": "#bc8f5a",
    "shelf": "#7f7f7f",
    "pillar": "#5a5a5a",
    "person": "#9467bd",
    "box": "#c49c94",
}
# Trajectory colour per method, shared by every world's plot (Figure 6 of the paper).
METHOD_COLORS = ("#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf")
# How a drawn flight ended: a cross for a collision, a ring for a small loop.
_END_MARKERS = {"collision": "x", "small_loop": "o"}
# Line width (points) of a wall per metre of its real thickness, so thick walls look thick.
_POINTS_PER_METRE = 12.0


def obstacle_corners(obstacle: Obstacle) -> np.ndarray:
    """(4, 2) corners of an obstacle's footprint on the floor, in plan metres."""
    w, d = obstacle.footprint
    yaw = math.radians(obstacle.yaw)
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[-w / 2, -d / 2], [w / 2, -d / 2], [w / 2, d / 2], [-w / 2, d / 2]])
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(obstacle.at)


def draw_floorplan(plan: FloorPlan, ax: Axes | None = None, poses: bool = True) -> Axes:
    """Draw a floor plan from above on ``ax`` (a new figure's axes when None) and return the axes.

    Walls are dark lines as thick as the walls, glass blue, obstacles filled footprints, and with
    ``poses`` the five start poses as numbered arrows (the number is the env seed that flies from it).
    """
    if ax is None:
        xmin, ymin, xmax, ymax = plan.bounds()
        width, height = max(xmax - xmin, 1.0), max(ymax - ymin, 1.0)
        scale = 9.0 / max(width, height)
        ax = Figure(figsize=(max(4.0, width * scale + 1.5), max(2.6, height * scale + 1.4))).add_subplot()
    for wall in plan.walls:
        pts = np.array(wall.points + ((wall.points[0],) if wall.closed else ()))
        ax.plot(pts[:, 0], pts[:, 1], color=WALL_COLOR, solid_capstyle="projecting",
                lw=max(1.0, wall.thickness * _POINTS_PER_METRE), zorder=3)
    for pane in plan.glass:
        pts = np.array(pane.points + ((pane.points[0],) if pane.closed else ()))
        ax.plot(pts[:, 0], pts[:, 1], color=GLASS_COLOR, lw=3.0, alpha=0.9, zorder=4)
    for obstacle in plan.obstacles:
        ax.add_patch(Polygon(obstacle_corners(obstacle), closed=True, zorder=2,
                             facecolor=OBSTACLE_COLORS.get(obstacle.type, "#999999"),
                             edgecolor="black", lw=0.5))
    if poses:
        arrow = 0.06 * max(1.0, min(15.0, max(np.ptp(np.array(plan.bounds()).reshape(2, 2), axis=0))))
        for i, pose in enumerate(plan.start_poses):
            x, y = pose.at
            yaw = math.radians(pose.yaw)
            ax.annotate("", xy=(x + 1.6 * arrow * math.cos(yaw), y + 1.6 * arrow * math.sin(yaw)),
                        xytext=(x, y), zorder=6, annotation_clip=True,
                        arrowprops={"arrowstyle": "-|>", "color": START_COLOR, "lw": 1.5})
            ax.plot([x], [y], "o", color=START_COLOR, ms=4, zorder=6)
            ax.text(x - 0.8 * arrow * math.cos(yaw), y - 0.8 * arrow * math.sin(yaw), str(i),
                    color=START_COLOR, fontsize=8, ha="center", va="center", zorder=6, clip_on=True)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(plan.name)
    ax.grid(True, lw=0.3, alpha=0.4)
    return ax


def draw_trajectories(ax: Axes, trajectories: Sequence[dict], color: str, label: str | None = None) -> Axes:
    """Draw flights over a map: each trajectory is ``{"xy": [[x, y], ...], "end_reason": str}``.

    Where a flight ended in a collision it gets a cross, where it ended spinning on the spot
    ("small_loop") a ring; one legend label per method."""
    for i, trajectory in enumerate(trajectories):
        xy = np.asarray(trajectory["xy"], dtype=float).reshape(-1, 2)
        if len(xy) == 0:
            continue
        ax.plot(xy[:, 0], xy[:, 1], color=color, lw=1.2, alpha=0.85, zorder=5,
                label=label if i == 0 else None)
        end = trajectory.get("end_reason")
        if end in _END_MARKERS:
            ax.plot([xy[-1, 0]], [xy[-1, 1]], _END_MARKERS[end], color=color, mfc="none", ms=7, mew=2, zorder=7)
    return ax


def save_figure(ax: Axes, path: str | Path, legend: bool = False) -> Path:
    """Write the figure that holds ``ax`` to ``path`` (format from the suffix: .png, .pdf, .svg)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure = ax.get_figure()
    figure.tight_layout()
    if legend and ax.get_legend_handles_labels()[0]:
        # Below the figure, so it never hides a flight.
        figure.legend(*ax.get_legend_handles_labels(), loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2,
                      fontsize=8, frameon=False)
    figure.savefig(path, dpi=130, bbox_inches="tight")
    return path


def save_map(plan: FloorPlan, path: str | Path) -> Path:
    """Draw a floor plan with its start poses and write it to ``path`` (.png, .pdf or .svg)."""
    return save_figure(draw_floorplan(plan), path)


def save_trajectory_map(plan: FloorPlan, flights: Iterable[tuple[str, Sequence[dict]]], path: str | Path) -> Path:
    """One world's map with every method's flights over it, one colour per method (the paper's Figure 6).

    ``flights`` yields ``(method label, trajectories)`` pairs in the order they should be coloured."""
    ax = draw_floorplan(plan)
    for (label, trajectories), color in zip(flights, METHOD_COLORS * 4):
        draw_trajectories(ax, trajectories, color, label)
    return save_figure(ax, path, legend=True)
