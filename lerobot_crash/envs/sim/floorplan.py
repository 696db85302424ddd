"""Floor plans: a building described as data.

A floor plan is a YAML file (JSON is valid YAML too). Lengths in metres, angles in degrees, colours
as RGB in [0, 1], plan coordinates x, y on the floor (z up, REP-103). Every field::

    name: hallway                 # world name (required)
    split: test                   # "train" or "test" (default "test" for a user's own file)
    description: a 2 m wide dead-end corridor
    ceiling_height: 2.8           # m, the ceiling covers the plan's bounding box
    floor: {texture: tile, color: [0.55, 0.52, 0.48]}       # a material, see below
    ceiling: {texture: plaster, color: [0.9, 0.9, 0.9]}
    walls:                        # opaque walls, each a polyline
      - points: [[0, -1], [30, -1], [30, 1], [0, 1]]
        closed: true              # also join the last point to the first
        thickness: 0.15           # m
        height: 2.8               # m (default: ceiling_height)
        material: {texture: plaster, color: [0.8, 0.78, 0.7]}
    glass:                        # transparent panes and doors, each a polyline
      - points: [[10, -1], [10, 1]]
        thickness: 0.02
        height: 2.2               # m
        frame: true               # a thin opaque frame around each pane, as doors have
    obstacles:                    # furniture and other static things
      - type: chair               # chair | table | shelf | pillar | person | box
        at: [5.0, 0.6]            # centre on the floor
        yaw: 30                   # deg
        size: [0.5, 0.5]          # footprint, m (default per type)
        height: 1.1               # m (default per type)
        material: {texture: wood, color: [0.4, 0.25, 0.1]}
    lights:
      - {at: [15, 0, 2.6], intensity: 0.6}
    start_poses:                  # exactly five, as the paper flies from five
      - {at: [2, 0], yaw: 0}

Materials: ``texture`` is one of :data:`TEXTURES` (the look of the surface), ``color`` its base
colour. A mistake in a file raises :class:`FloorPlanError` naming the field, its line and what is
allowed.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

TEXTURES = ("plaster", "concrete", "brick", "wood", "tile", "carpet", "metal", "fabric", "flat")
OBSTACLE_TYPES = ("chair", "table", "shelf", "pillar", "person", "box")
SPLITS = ("train", "test")
N_START_POSES = 5
MAX_LIGHTS = 8

# Footprint (m) and height (m) of each obstacle type when the file gives none: office furniture sizes.
# Chairs have high office backs (1.1 m) so they stand in the way of a drone flying at about 1 m.
OBSTACLE_DEFAULTS: dict[str, tuple[tuple[float, float], float]] = {
    "chair": ((0.5, 0.5), 1.1),
    "table": ((1.2, 0.8), 0.75),
    "shelf": ((1.0, 0.4), 1.9),
    "pillar": ((0.5, 0.5), 2.8),
    "person": ((0.5, 0.3), 1.75),
    "box": ((0.6, 0.6), 1.2),
}


class FloorPlanError(ValueError):
    """A floor-plan file that cannot be read: the message names the field, its line and what is allowed."""


Point = tuple[float, float]
Segment = tuple[Point, Point]


def polyline_segments(points: tuple[Point, ...], closed: bool) -> list[Segment]:
    pts = list(points) + ([points[0]] if closed else [])
    return list(zip(pts[:-1], pts[1:]))


@dataclass(frozen=True)
class Material:
    texture: str = "plaster"
    color: tuple[float, float, float] = (0.8, 0.8, 0.8)


@dataclass(frozen=True)
class Wall:
    points: tuple[tuple[float, float], ...]
    closed: bool = False
    thickness: float = 0.15
    height: float | None = None
    material: Material = Material()

    def segments(self) -> list[Segment]:
        return polyline_segments(self.points, self.closed)


@dataclass(frozen=True)
class Glass:
    points: tuple[tuple[float, float], ...]
    closed: bool = False
    thickness: float = 0.02
    height: float = 2.2
    frame: bool = True

    def segments(self) -> list[Segment]:
        return polyline_segments(self.points, self.closed)


@dataclass(frozen=True)
class Obstacle:
    type: str
    at: tuple[float, float]
    yaw: float = 0.0
    size: tuple[float, float] | None = None
    height: float | None = None
    material: Material = Material("wood", (0.45, 0.3, 0.18))

    @property
    def footprint(self) -> tuple[float, float]:
        return self.size if self.size is not None else OBSTACLE_DEFAULTS[self.type][0]

    @property
    def top(self) -> float:
        return self.height if self.height is not None else OBSTACLE_DEFAULTS[self.type][1]


@dataclass(frozen=True)
class Light:
    at: tuple[float, float, float]
    intensity: float = 0.6


@dataclass(frozen=True)
class StartPose:
    at: tuple[float, float]
    yaw: float = 0.0


@dataclass(frozen=True)
class FloorPlan:
    name: str
    start_poses: tuple[StartPose, ...]
    split: str = "test"
    description: str = ""
    ceiling_height: float = 2.8
    floor: Material = Material("tile", (0.5, 0.48, 0.45))
    ceiling: Material = Material("plaster", (0.92, 0.92, 0.9))
    walls: tuple[Wall, ...] = ()
    glass: tuple[Glass, ...] = ()
    obstacles: tuple[Obstacle, ...] = ()
    lights: tuple[Light, ...] = ()

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of everything in the plan, in metres."""
        xs: list[float] = []
        ys: list[float] = []
        for w in (*self.walls, *self.glass):
            xs += [p[0] for p in w.points]
            ys += [p[1] for p in w.points]
        for o in self.obstacles:
            r = math.hypot(*o.footprint) / 2
            xs += [o.at[0] - r, o.at[0] + r]
            ys += [o.at[1] - r, o.at[1] + r]
        xs += [p.at[0] for p in self.start_poses]
        ys += [p.at[1] for p in self.start_poses]
        return min(xs), min(ys), max(xs), max(ys)

    def to_dict(self) -> dict[str, Any]:
        """The plan as plain data, in the file format (so ``dump`` then ``load`` gives it back)."""
        return _to_plain(self)


def _to_plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value):
        return {f.name: _to_plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if getattr(value, f.name) is not None}
    if isinstance(value, tuple | list):
        return [_to_plain(v) for v in value]
    return value


# --- reading, with the line of every field --------------------------------------------------------


def _where(node: yaml.Node) -> str:
    return f"line {node.start_mark.line + 1}"


def _fail(path: str, node: yaml.Node, problem: str, source: str) -> FloorPlanError:
    return FloorPlanError(f"{source}: `{path}` ({_where(node)}): {problem}")


class _Reader:
    def __init__(self, source: str):
        self.source = source

    def scalar(self, node: yaml.Node, path: str) -> Any:
        if not isinstance(node, yaml.ScalarNode):
            raise _fail(path, node, "expected a single value", self.source)
        return yaml.safe_load(node.value) if node.style is None else node.value

    def number(self, node: yaml.Node, path: str, positive: bool = False) -> float:
        value = self.scalar(node, path)
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise _fail(path, node, f"expected a number, got {node.value!r}", self.source)
        if positive and value <= 0:
            raise _fail(path, node, f"must be greater than 0, got {value}", self.source)
        return float(value)

    def boolean(self, node: yaml.Node, path: str) -> bool:
        value = self.scalar(node, path)
        if not isinstance(value, bool):
            raise _fail(path, node, f"expected true or false, got {node.value!r}", self.source)
        return value

    def text(self, node: yaml.Node, path: str, allowed: tuple[str, ...] | None = None) -> str:
        value = self.scalar(node, path)
        if not isinstance(value, str):
            value = node.value
        if allowed is not None and value not in allowed:
            hint = difflib.get_close_matches(value, allowed, n=1)
            did_you_mean = f" (did you mean {hint[0]!r}?)" if hint else ""
            raise _fail(path, node, f"{value!r} is not allowed{did_you_mean}; allowed: "
                        f"{', '.join(allowed)}", self.source)
        return value

    def vector(self, node: yaml.Node, path: str, n: int, unit_range: bool = False) -> tuple[float, ...]:
        if not isinstance(node, yaml.SequenceNode) or len(node.value) != n:
            raise _fail(path, node, f"expected a list of {n} numbers, like [{', '.join(['0'] * n)}]",
                        self.source)
        values = tuple(self.number(v, f"{path}[{i}]") for i, v in enumerate(node.value))
        if unit_range and not all(0.0 <= v <= 1.0 for v in values):
            raise _fail(path, node, "colour components must lie in [0, 1]", self.source)
        return values

    def sequence(self, node: yaml.Node, path: str) -> list[yaml.Node]:
        if not isinstance(node, yaml.SequenceNode):
            raise _fail(path, node, "expected a list (items starting with '-')", self.source)
        return node.value

    def mapping(self, node: yaml.Node, path: str, allowed: tuple[str, ...],
                required: tuple[str, ...] = ()) -> dict[str, yaml.Node]:
        if not isinstance(node, yaml.MappingNode):
            raise _fail(path, node, f"expected a mapping with fields {', '.join(allowed)}", self.source)
        fields: dict[str, yaml.Node] = {}
        for key_node, value_node in node.value:
            key = str(key_node.value)
            if key not in allowed:
                hint = difflib.get_close_matches(key, allowed, n=1)
                did_you_mean = f"did you mean {hint[0]!r}? " if hint else ""
                raise _fail(f"{path}.{key}" if path else key, key_node,
                            f"unknown field; {did_you_mean}allowed: {', '.join(allowed)}", self.source)
            if key in fields:
                raise _fail(f"{path}.{key}" if path else key, key_node, "given twice", self.source)
            fields[key] = value_node
        for key in required:
            if key not in fields:
                raise _fail(path or "(top level)", node, f"missing required field {key!r}", self.source)
        return fields

    # -- the plan's parts --

    def material(self, node: yaml.Node, path: str, default: Material) -> Material:
        f = self.mapping(node, path, ("texture", "color"))
        return Material(
            texture=self.text(f["texture"], f"{path}.texture", TEXTURES) if "texture" in f else default.texture,
            color=self.vector(f["color"], f"{path}.color", 3, unit_range=True) if "color" in f else default.color,
        )

    def points(self, node: yaml.Node, path: str) -> tuple[tuple[float, float], ...]:
        items = self.sequence(node, path)
        if len(items) < 2:
            raise _fail(path, node, "a polyline needs at least 2 points", self.source)
        pts = tuple(self.vector(p, f"{path}[{i}]", 2) for i, p in enumerate(items))
        for i, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
            if a == b:
                raise _fail(f"{path}[{i + 1}]", items[i + 1], "repeats the previous point", self.source)
        return pts  # type: ignore[return-value]

    def wall(self, node: yaml.Node, path: str) -> Wall:
        f = self.mapping(node, path, ("points", "closed", "thickness", "height", "material"), ("points",))
        d = Wall(points=((0, 0), (1, 0)))
        return Wall(
            points=self.points(f["points"], f"{path}.points"),
            closed=self.boolean(f["closed"], f"{path}.closed") if "closed" in f else d.closed,
            thickness=self.number(f["thickness"], f"{path}.thickness", True) if "thickness" in f else d.thickness,
            height=self.number(f["height"], f"{path}.height", True) if "height" in f else None,
            material=self.material(f["material"], f"{path}.material", d.material) if "material" in f else d.material,
        )

    def glass(self, node: yaml.Node, path: str) -> Glass:
        f = self.mapping(node, path, ("points", "closed", "thickness", "height", "frame"), ("points",))
        d = Glass(points=((0, 0), (1, 0)))
        return Glass(
            points=self.points(f["points"], f"{path}.points"),
            closed=self.boolean(f["closed"], f"{path}.closed") if "closed" in f else d.closed,
            thickness=self.number(f["thickness"], f"{path}.thickness", True) if "thickness" in f else d.thickness,
            height=self.number(f["height"], f"{path}.height", True) if "height" in f else d.height,
            frame=self.boolean(f["frame"], f"{path}.frame") if "frame" in f else d.frame,
        )

    def obstacle(self, node: yaml.Node, path: str) -> Obstacle:
        f = self.mapping(node, path, ("type", "at", "yaw", "size", "height", "material"), ("type", "at"))
        kind = self.text(f["type"], f"{path}.type", OBSTACLE_TYPES)
        d = Obstacle(type=kind, at=(0, 0))
        size = self.vector(f["size"], f"{path}.size", 2) if "size" in f else None
        if size is not None and min(size) <= 0:
            raise _fail(f"{path}.size", f["size"], "both sides must be greater than 0", self.source)
        return Obstacle(
            type=kind,
            at=self.vector(f["at"], f"{path}.at", 2),  # type: ignore[arg-type]
            yaw=self.number(f["yaw"], f"{path}.yaw") if "yaw" in f else 0.0,
            size=size,  # type: ignore[arg-type]
            height=self.number(f["height"], f"{path}.height", True) if "height" in f else None,
            material=self.material(f["material"], f"{path}.material", d.material) if "material" in f else d.material,
        )

    def light(self, node: yaml.Node, path: str) -> Light:
        f = self.mapping(node, path, ("at", "intensity"), ("at",))
        return Light(
            at=self.vector(f["at"], f"{path}.at", 3),  # type: ignore[arg-type]
            intensity=self.number(f["intensity"], f"{path}.intensity", True) if "intensity" in f else 0.6,
        )

    def start_pose(self, node: yaml.Node, path: str) -> StartPose:
        f = self.mapping(node, path, ("at", "yaw"), ("at",))
        return StartPose(
            at=self.vector(f["at"], f"{path}.at", 2),  # type: ignore[arg-type]
            yaw=self.number(f["yaw"], f"{path}.yaw") if "yaw" in f else 0.0,
        )

    def plan(self, node: yaml.Node | None) -> FloorPlan:
        if node is None:
            raise FloorPlanError(f"{self.source}: the file is empty; see lerobot_crash/envs/sim/floorplan.py "
                                 "for the format")
        top = ("name", "split", "description", "ceiling_height", "floor", "ceiling", "walls", "glass",
               "obstacles", "lights", "start_poses")
        f = self.mapping(node, "", top, ("name", "start_poses"))
        d = FloorPlan(name="", start_poses=())
        poses_node = f["start_poses"]
        poses = tuple(self.start_pose(p, f"start_poses[{i}]")
                      for i, p in enumerate(self.sequence(poses_node, "start_poses")))
        if len(poses) != N_START_POSES:
            raise _fail("start_poses", poses_node, f"needs exactly {N_START_POSES} poses (seeds 0-4 fly "
                        f"from them), got {len(poses)}", self.source)

        def many(key: str, read):
            if key not in f:
                return ()
            return tuple(read(item, f"{key}[{i}]") for i, item in enumerate(self.sequence(f[key], key)))

        plan = FloorPlan(
            name=self.text(f["name"], "name"),
            start_poses=poses,
            split=self.text(f["split"], "split", SPLITS) if "split" in f else d.split,
            description=self.text(f["description"], "description") if "description" in f else "",
            ceiling_height=(self.number(f["ceiling_height"], "ceiling_height", True)
                            if "ceiling_height" in f else d.ceiling_height),
            floor=self.material(f["floor"], "floor", d.floor) if "floor" in f else d.floor,
            ceiling=self.material(f["ceiling"], "ceiling", d.ceiling) if "ceiling" in f else d.ceiling,
            walls=many("walls", self.wall),
            glass=many("glass", self.glass),
            obstacles=many("obstacles", self.obstacle),
            lights=many("lights", self.light),
        )
        if len(plan.lights) > MAX_LIGHTS:
            raise _fail("lights", f["lights"], f"at most {MAX_LIGHTS} lights (what MuJoCo's renderer "
                        f"draws), got {len(plan.lights)}", self.source)
        if not plan.walls and not plan.glass:
            raise _fail("walls", node, "a building needs at least one wall or glass pane", self.source)
        return plan


def loads(text: str, source: str = "<string>") -> FloorPlan:
    """Read a floor plan from YAML (or JSON) text; ``source`` names it in error messages."""
    try:
        node = yaml.compose(text)
    except yaml.YAMLError as exc:
        raise FloorPlanError(f"{source}: not valid YAML: {exc}") from exc
    return _Reader(source).plan(node)


def load(path: str | Path) -> FloorPlan:
    """Read a floor-plan file."""
    path = Path(path)
    if not path.is_file():
        raise FloorPlanError(f"{path}: no such floor-plan file")
    return loads(path.read_text(), source=str(path))


def dumps(plan: FloorPlan) -> str:
    """The plan as YAML in the file format."""
    return yaml.safe_dump(plan.to_dict(), sort_keys=False, default_flow_style=None)
