"""The clearance grid: how far each place of a floor plan is from everything, and random free places."""

from __future__ import annotations

import numpy as np
import pytest

from lerobot_crash.envs.sim.clearance import ClearanceGrid
from lerobot_crash.envs.sim.floorplan import FloorPlan, Obstacle, StartPose, Wall

# A 3 m wide, 20 m long corridor (walls 0.15 m thick, faces at y = +-1.425) with a 0.5 m pillar at
# x = 8, and a closed 2 m x 2 m box north of it that no flight can reach.
CORRIDOR = FloorPlan(
    name="pillar_corridor",
    walls=(Wall(((0, -1.5), (20, -1.5), (20, 1.5), (0, 1.5)), closed=True),
           Wall(((5, 4), (7, 4), (7, 6), (5, 6)), closed=True)),
    obstacles=(Obstacle("pillar", (8.0, 0.0)),),
    start_poses=(StartPose((2.0, 0.0), 0.0),) * 5,
)


def test_clearance_is_the_distance_to_the_nearest_wall_or_obstacle():
    grid = ClearanceGrid(CORRIDOR, resolution_m=0.1)
    assert grid.clearance_at((3.0, 0.0)) == pytest.approx(1.425, abs=0.08)
    assert grid.clearance_at((3.0, 1.0)) == pytest.approx(0.425, abs=0.08)
    # The pillar's 0.5 m x 0.5 m footprint at x = 8: half a metre from its face.
    assert grid.clearance_at((7.25, 0.0)) == pytest.approx(0.5, abs=0.08)
    assert grid.clearance_at((8.0, 0.0)) == 0.0


def test_random_places_cover_the_building_and_keep_their_clearance():
    grid = ClearanceGrid(CORRIDOR)
    rng = np.random.default_rng(0)
    places = grid.random_places(rng, 400, 0.75)
    # Inside the corridor, never in the walled-off box beyond it, never near the pillar or a wall.
    assert np.all((places[:, 0] > 0) & (places[:, 0] < 20) & (np.abs(places[:, 1]) < 1.5))
    assert all(grid.clearance_at(p) >= 0.75 - 0.08 for p in places)
    assert not np.any(np.hypot(places[:, 0] - 8.0, places[:, 1]) < 0.75)
    # Spread along its whole length, not bunched at the start poses.
    assert places[:, 0].min() < 2.0 and places[:, 0].max() > 18.0
    assert np.histogram(places[:, 0], bins=4, range=(0, 20))[0].min() > 60


def test_a_plan_with_no_room_anywhere_is_a_clear_error():
    grid = ClearanceGrid(CORRIDOR)
    with pytest.raises(ValueError, match="no place inside is 2.0 m from everything"):
        grid.random_places(np.random.default_rng(0), 1, 2.0)
