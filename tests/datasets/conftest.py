"""Small worlds and small images keep these tests fast: a room a few metres across, 32 x 18 frames."""

from __future__ import annotations

from pathlib import Path

import pytest

from lerobot_crash.envs.sim.floorplan import loads

# A 9 x 5 m room with a glass pane across one corner and a chair: runs of 1 to 9 m.
ROOM = """
name: test_room
split: train
description: a small room for the dataset tests
walls:
  - points: [[0, 0], [9, 0], [9, 5], [0, 5]]
    closed: true
glass:
  - points: [[7, 5], [9, 3]]
obstacles:
  - {type: chair, at: [6.5, 1.0]}
start_poses:
  - {at: [2.0, 2.5], yaw: 0}
  - {at: [3.0, 1.5], yaw: 90}
  - {at: [4.5, 2.5], yaw: 180}
  - {at: [2.5, 3.5], yaw: -45}
  - {at: [5.0, 3.0], yaw: 30}
"""

# The same room, wider: a second world.
HALL = ROOM.replace("test_room", "test_hall").replace("[0, 0], [9, 0], [9, 5], [0, 5]", "[0, 0], [12, 0], [12, 5], [0, 5]")

# Image size of the test simulators and datasets.
IMAGE = {"image_width": 32, "image_height": 18}


@pytest.fixture(scope="session")
def image() -> dict:
    return dict(IMAGE)


@pytest.fixture(scope="session")
def worlds(tmp_path_factory) -> list[str]:
    """Floor-plan files of the two test worlds."""
    folder = tmp_path_factory.mktemp("worlds")
    paths = []
    for text in (ROOM, HALL):
        plan = loads(text)
        path = folder / f"{plan.name}.yaml"
        path.write_text(text)
        paths.append(str(path))
    return paths


@pytest.fixture(scope="session")
def collected(worlds, tmp_path_factory):
    """A small crash dataset collected in the two test worlds by two worker processes, and the
    collection's summary. Read it, never change it: copy it first."""
    from lerobot_crash.datasets.collect import CollectConfig, collect

    out = tmp_path_factory.mktemp("collect") / "crashes"
    summary = collect(CollectConfig(out=out, crashes=6, worlds=",".join(worlds), repo_id="local/test_crashes",
                                    workers=2, **IMAGE), progress=False)
    return out, summary


@pytest.fixture(scope="session")
def room():
    return loads(ROOM)


@pytest.fixture(scope="session")
def tree_digest():
    """Every file under a root and its bytes: to show that something was left untouched."""

    def digest(root: Path) -> dict[str, bytes]:
        return {str(p.relative_to(root)): p.read_bytes() for p in sorted(Path(root).rglob("*")) if p.is_file()}

    return digest
