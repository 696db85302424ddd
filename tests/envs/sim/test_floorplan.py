"""Floor-plan files: the format reads back what it says, and a mistake names its field and line."""

import pytest

from lerobot_crash.envs.sim import floorplan
from lerobot_crash.envs.sim.floorplan import FloorPlanError
from lerobot_crash.envs.sim.worlds import TEST_WORLDS, WORLDS_DIR

GOOD = """\
name: box_room
walls:
  - points: [[0, 0], [6, 0], [6, 4], [0, 4]]
    closed: true
glass:
  - points: [[3, 0], [3, 2]]
obstacles:
  - {type: chair, at: [4, 2], yaw: 30}
start_poses:
  - {at: [1, 1]}
  - {at: [1, 2], yaw: 90}
  - {at: [1, 3]}
  - {at: [2, 1]}
  - {at: [2, 3]}
"""


def test_a_plan_reads_back_its_fields():
    plan = floorplan.loads(GOOD)
    assert plan.name == "box_room"
    assert len(plan.walls[0].segments()) == 4  # closed: the last point joins the first
    assert plan.obstacles[0].type == "chair" and plan.obstacles[0].yaw == 30
    assert plan.start_poses[1].yaw == 90
    assert plan.bounds() == (0, 0, 6, 4)


def test_dump_then_load_gives_the_same_plan():
    plan = floorplan.loads(GOOD)
    assert floorplan.loads(floorplan.dumps(plan)) == plan


@pytest.mark.parametrize("name", TEST_WORLDS)
def test_built_in_files_are_valid(name):
    assert floorplan.load(WORLDS_DIR / f"{name}.yaml").name == name


@pytest.mark.parametrize(
    "broken, field, line, hint",
    [
        (GOOD.replace("closed: true", "clossed: true"), "walls[0].clossed", 4, "did you mean 'closed'"),
        (GOOD.replace("type: chair", "type: sofa"), "obstacles[0].type", 8, "allowed: chair, table"),
        (GOOD.replace("[6, 4]", "[6, four]"), "walls[0].points[2][1]", 3, "expected a number"),
        (GOOD.replace("  - {at: [2, 3]}\n", ""), "start_poses", 10, "exactly 5"),
        (GOOD.replace("[[3, 0], [3, 2]]", "[[3, 0]]"), "glass[0].points", 6, "at least 2 points"),
        (GOOD.replace("name: box_room\n", ""), "(top level)", 1, "missing required field 'name'"),
    ],
)
def test_a_mistake_names_the_field_its_line_and_what_is_allowed(broken, field, line, hint):
    with pytest.raises(FloorPlanError) as err:
        floorplan.loads(broken, source="my_building.yaml")
    message = str(err.value)
    assert message.startswith("my_building.yaml: ")
    assert f"`{field}`" in message
    assert f"line {line}" in message
    assert hint in message


def test_not_yaml_at_all_is_reported_as_such():
    with pytest.raises(FloorPlanError, match="not valid YAML"):
        floorplan.loads("walls: [[0, 0]", source="x.yaml")


def test_a_missing_file_is_reported_with_its_path(tmp_path):
    with pytest.raises(FloorPlanError, match="no such floor-plan file"):
        floorplan.load(tmp_path / "nope.yaml")
