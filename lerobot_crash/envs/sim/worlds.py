"""The built-in worlds: the paper's six test buildings and twenty generated training buildings.

Test worlds are floor-plan files in ``worlds/`` (modelled on the paper's section IV-B). Training
worlds ``train_00`` ... ``train_19`` are generated from their index as seed: office blocks with
corridors between them, open halls, rooms with doorways, clutter, glass, and varied textures and
lighting. Two of them (``train_18``, ``train_19``) are variants of ``nsh_4th_floor`` and
``nsh_entrance``, as in the paper two of the six test environments were seen in training; nothing of
the other four test worlds is used to make them.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from lerobot_crash.envs.sim import floorplan
from lerobot_crash.envs.sim.floorplan import (
    N_START_POSES,
    FloorPlan,
    FloorPlanError,
    Glass,
    Light,
    Material,
    Obstacle,
    StartPose,
    Wall,
)

WORLDS_DIR = Path(__file__).parent / "worlds"
TEST_WORLDS = ("glass_door", "nsh_4th_floor", "nsh_entrance", "wean_hall", "hallway", "hallway_with_chairs")
N_TRAINING_WORLDS = 20
TRAINING_WORLDS = tuple(f"train_{i:02d}" for i in range(N_TRAINING_WORLDS))
# Training worlds that are variants of a test world, as in the paper (seen in training).
TEST_WORLD_VARIANTS = {"train_18": "nsh_4th_floor", "train_19": "nsh_entrance"}
# Clearance (m) a generated start pose keeps from every wall and obstacle.
START_CLEARANCE_M = 0.9


def world_names(split: str | None = None) -> tuple[str, ...]:
    """Names of the built-in worlds of a split ("train", "test"), or all of them."""
    if split == "test":
        return TEST_WORLDS
    if split == "train":
        return TRAINING_WORLDS
    if split is None:
        return TEST_WORLDS + TRAINING_WORLDS
    raise ValueError(f"unknown split {split!r}; use 'train', 'test' or None")


def load_world(name: str) -> FloorPlan:
    """A built-in world by name, or a floor-plan file by path (anything ending in .yaml/.yml/.json)."""
    if name in TEST_WORLDS:
        return floorplan.load(WORLDS_DIR / f"{name}.yaml")
    if name in TRAINING_WORLDS:
        return generate_training_world(int(name.split("_")[1]))
    if name.endswith((".yaml", ".yml", ".json")):
        return floorplan.load(name)
    raise FloorPlanError(f"unknown world {name!r}: use one of {', '.join(world_names())}, "
                         "or the path of a floor-plan file (.yaml)")


# --- generation --------------------------------------------------------------------------------

_PALETTE = {
    "plaster": [(0.85, 0.83, 0.76), (0.78, 0.82, 0.86), (0.9, 0.88, 0.82), (0.7, 0.75, 0.7), (0.88, 0.8, 0.7)],
    "concrete": [(0.6, 0.6, 0.58), (0.5, 0.5, 0.52), (0.66, 0.62, 0.56)],
    "brick": [(0.6, 0.32, 0.22), (0.55, 0.45, 0.4), (0.7, 0.5, 0.35)],
    "wood": [(0.55, 0.38, 0.22), (0.7, 0.55, 0.35), (0.4, 0.28, 0.18)],
    "tile": [(0.6, 0.58, 0.55), (0.8, 0.8, 0.78), (0.45, 0.4, 0.38)],
    "carpet": [(0.3, 0.33, 0.4), (0.4, 0.3, 0.28), (0.35, 0.35, 0.32), (0.25, 0.35, 0.3)],
    "metal": [(0.75, 0.75, 0.78), (0.4, 0.42, 0.45)],
    "fabric": [(0.15, 0.15, 0.17), (0.55, 0.12, 0.1), (0.2, 0.3, 0.55), (0.3, 0.45, 0.3)],
    "flat": [(0.9, 0.9, 0.9), (0.8, 0.75, 0.65), (0.6, 0.65, 0.7)],
}
_WALL_TEXTURES = ("plaster", "plaster", "concrete", "brick", "wood", "flat", "tile")
_FLOOR_TEXTURES = ("carpet", "tile", "wood", "concrete")


def _material(rng: np.random.Generator, textures: tuple[str, ...]) -> Material:
    texture = str(rng.choice(textures))
    base = _PALETTE[texture][int(rng.integers(len(_PALETTE[texture])))]
    jitter = rng.uniform(-0.06, 0.06, size=3)
    return Material(texture, tuple(float(np.clip(c + j, 0.05, 0.95).round(3)) for c, j in zip(base, jitter)))


def _rect(x0: float, y0: float, x1: float, y1: float) -> tuple[tuple[float, float], ...]:
    return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))


def _clutter(rng: np.random.Generator, kinds: tuple[str, ...], box: tuple[float, float, float, float],
             n: int) -> list[Obstacle]:
    x0, y0, x1, y1 = box
    out = []
    for _ in range(n):
        kind = str(rng.choice(kinds))
        out.append(Obstacle(
            kind,
            (round(float(rng.uniform(x0, x1)), 2), round(float(rng.uniform(y0, y1)), 2)),
            yaw=round(float(rng.uniform(-180, 180)), 1),
            material=_material(rng, ("fabric", "wood", "metal") if kind != "pillar" else ("concrete", "plaster")),
        ))
    return out


def _office_blocks(rng: np.random.Generator):
    """A grid of office blocks with corridors between them; some blocks glass-fronted."""
    nx, ny = int(rng.integers(2, 5)), int(rng.integers(2, 4))
    widths = rng.uniform(1.6, 3.0, size=(nx + 1) + (ny + 1))
    cols, rows = widths[:nx + 1], widths[nx + 1:]
    block_x, block_y = rng.uniform(4, 9, size=nx), rng.uniform(3, 7, size=ny)
    xs = np.concatenate([[0], np.cumsum(np.ravel(np.column_stack([cols[:-1], block_x])))])
    ys = np.concatenate([[0], np.cumsum(np.ravel(np.column_stack([rows[:-1], block_y])))])
    width, height = xs[-1] + cols[-1], ys[-1] + rows[-1]
    outer = _material(rng, _WALL_TEXTURES)
    walls = [Wall(_rect(0, 0, width, height), closed=True, material=outer)]
    glass, obstacles = [], []
    for i in range(nx):
        for j in range(ny):
            x0, x1 = xs[2 * i + 1], xs[2 * i + 2]
            y0, y1 = ys[2 * j + 1], ys[2 * j + 2]
            if rng.random() < 0.12:
                continue  # a missing block: a small hall
            mat = _material(rng, _WALL_TEXTURES)
            if rng.random() < 0.3:  # glass-fronted office: the south face is glass, furniture inside
                g0, g1 = x0 + 0.2 * (x1 - x0), x0 + 0.8 * (x1 - x0)
                walls.append(Wall(((g1, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0), (g0, y0)), material=mat))
                glass.append(Glass(((g0, y0), ((g0 + g1) / 2, y0), (g1, y0)), height=2.8))
                obstacles += _clutter(rng, ("table", "chair", "shelf"), (x0 + 0.8, y0 + 0.8, x1 - 0.8, y1 - 0.8), 3)
            else:
                walls.append(Wall(_rect(x0, y0, x1, y1), closed=True, material=mat))
    return walls, glass, obstacles, (width, height)


def _open_hall(rng: np.random.Generator):
    """A large hall with pillars, dining sets, shelves and people; glass along one side."""
    width, height = rng.uniform(14, 24), rng.uniform(10, 18)
    walls = [Wall(((0, 0), (width, 0), (width, height), (0, height), (0, height * 0.6)),
                  material=_material(rng, _WALL_TEXTURES)),
             Wall(((-3, height * 0.6), (-3, 0)), material=_material(rng, ("concrete", "brick"))),
             Wall(((-3, 0), (0, 0)), material=_material(rng, ("concrete",)))]
    glass = [Glass(((0, height * 0.6), (0, height * 0.3), (0, 0)), height=2.8)]
    obstacles = _clutter(rng, ("pillar", "table", "chair", "chair", "person", "shelf", "box"),
                         (1.5, 1.5, width - 1.5, height - 1.5), int(rng.integers(10, 22)))
    return walls, glass, obstacles, (width, height)


def _rooms(rng: np.random.Generator):
    """Rooms in a row off a corridor, each joined to it by a doorway."""
    n = int(rng.integers(3, 6))
    room_w, room_d, corridor = rng.uniform(4, 7), rng.uniform(4, 7), rng.uniform(1.8, 2.6)
    width, height = n * room_w, room_d + corridor
    walls = [Wall(_rect(0, 0, width, height), closed=True, material=_material(rng, _WALL_TEXTURES))]
    inner = _material(rng, _WALL_TEXTURES)
    for k in range(n):
        x0 = k * room_w
        door = x0 + rng.uniform(0.8, room_w - 2.0)
        walls.append(Wall(((x0, corridor), (door, corridor)), material=inner))
        walls.append(Wall(((door + 1.1, corridor), (x0 + room_w, corridor)), material=inner))
        if k:
            walls.append(Wall(((x0, corridor), (x0, height)), material=inner))
    obstacles = _clutter(rng, ("chair", "table", "shelf", "box", "person"),
                         (0.8, corridor + 0.8, width - 0.8, height - 0.8), int(rng.integers(4, 10)))
    obstacles += _clutter(rng, ("box", "person", "chair"), (1.0, 0.5, width - 1.0, corridor - 0.5),
                          int(rng.integers(0, 3)))
    return walls, [], obstacles, (width, height)


def _variant(rng: np.random.Generator, name: str):
    """A test world re-dressed: mirrored, new materials, its obstacles moved a little."""
    plan = floorplan.load(WORLDS_DIR / f"{name}.yaml")
    xmin, ymin, xmax, ymax = plan.bounds()

    def mirror(p):
        return (round(p[0] - xmin, 3), round(ymax - p[1], 3))

    walls = [dataclasses.replace(w, points=tuple(mirror(p) for p in w.points),
                                 material=_material(rng, _WALL_TEXTURES)) for w in plan.walls]
    glass = [dataclasses.replace(g, points=tuple(mirror(p) for p in g.points)) for g in plan.glass]
    obstacles = [dataclasses.replace(o, at=mirror((o.at[0] + rng.uniform(-0.4, 0.4), o.at[1] + rng.uniform(-0.4, 0.4))),
                                     yaw=round(float(rng.uniform(-180, 180)), 1), material=_material(rng, ("fabric", "wood", "metal")))
                 for o in plan.obstacles]
    return walls, glass, obstacles, (xmax - xmin, ymax - ymin)


def _free_poses(rng: np.random.Generator, plan: FloorPlan, size: tuple[float, float], n: int) -> list[StartPose]:
    """n start poses in free space, at least START_CLEARANCE_M from walls, glass and obstacles."""
    segments = [s for w in (*plan.walls, *plan.glass) for s in w.segments()]
    poses: list[StartPose] = []
    for _ in range(5000):
        p = np.array([rng.uniform(0, size[0]), rng.uniform(0, size[1])])
        if any(_distance_to_segment(p, np.array(a), np.array(b)) < START_CLEARANCE_M for a, b in segments):
            continue
        if any(np.linalg.norm(p - o.at) < START_CLEARANCE_M + max(o.footprint) / 2 for o in plan.obstacles):
            continue
        if not _enclosed(p, segments):
            continue
        poses.append(StartPose((round(float(p[0]), 2), round(float(p[1]), 2)), round(float(rng.uniform(-180, 180)), 1)))
        if len(poses) == n:
            return poses
    raise RuntimeError(f"{plan.name}: could not place {n} start poses in free space")


def _distance_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def _enclosed(p: np.ndarray, segments) -> bool:
    """Whether every horizontal ray from p meets a wall: p is inside the building, not outside it."""
    for heading in np.linspace(0, 2 * math.pi, 16, endpoint=False):
        d = np.array([math.cos(heading), math.sin(heading)])
        hit = False
        for a, b in segments:
            a, e = np.array(a), np.array(b) - np.array(a)
            denom = d[0] * e[1] - d[1] * e[0]
            if abs(denom) < 1e-12:
                continue
            w = a - p
            t = (w[0] * e[1] - w[1] * e[0]) / denom
            u = (w[0] * d[1] - w[1] * d[0]) / denom
            if t > 0 and 0 <= u <= 1:
                hit = True
                break
        if not hit:
            return False
    return True


def generate_training_world(index: int) -> FloorPlan:
    """Training world ``train_<index>``, the same for the same index on every machine."""
    if not 0 <= index < N_TRAINING_WORLDS:
        raise FloorPlanError(f"training worlds are train_00 ... train_{N_TRAINING_WORLDS - 1:02d}, got index {index}")
    name = f"train_{index:02d}"
    rng = np.random.default_rng(1000 + index)
    if name in TEST_WORLD_VARIANTS:
        kind = f"variant of {TEST_WORLD_VARIANTS[name]}"
        walls, glass, obstacles, size = _variant(rng, TEST_WORLD_VARIANTS[name])
    else:
        kind = ("office blocks and corridors", "open hall", "rooms off a corridor")[index % 3]
        make = (_office_blocks, _open_hall, _rooms)[index % 3]
        walls, glass, obstacles, size = make(rng)
    lights = tuple(Light((round(float(rng.uniform(0, size[0])), 2), round(float(rng.uniform(0, size[1])), 2), 2.6),
                         round(float(rng.uniform(0.3, 0.8)), 2)) for _ in range(int(rng.integers(3, 9))))
    plan = FloorPlan(
        name=name, split="train", description=kind, start_poses=(),
        floor=_material(rng, _FLOOR_TEXTURES), ceiling=_material(rng, ("plaster", "flat", "tile")),
        walls=tuple(walls), glass=tuple(glass), obstacles=tuple(obstacles), lights=lights,
    )
    return dataclasses.replace(plan, start_poses=tuple(_free_poses(rng, plan, size, N_START_POSES)))

