"""A floor plan as a MuJoCo scene (MJCF text), with the drone in it.

Every static geom is named ``<surface>:<index>[/<part>]`` so that a contact tells what was hit
(``wall``, ``glass``, ``frame``, ``chair``, ``table``, ``shelf``, ``pillar``, ``person``, ``box``,
``floor``, ``ceiling``). The drone's hull is ``drone_hull``; it sits in geom group 3, which the
renderer does not draw, so the front camera is never blocked by its own hull.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

from lerobot_crash.envs.sim.drone import DroneParams
from lerobot_crash.envs.sim.floorplan import FloorPlan, Material, Obstacle

HULL_GEOM = "drone_hull"
DRONE_BODY = "drone"
FRONT_CAMERA = "front"

# Vertical field of view (deg) of a 16:9 image whose diagonal sees 92 deg, as the AR.Drone 2.0's
# front camera: tan(vfov/2) = tan(46 deg) * 9 / sqrt(16^2 + 9^2).
FRONT_CAMERA_FOVY_DEG = math.degrees(2 * math.atan(math.tan(math.radians(46)) * 9 / math.hypot(16, 9)))

GLASS_RGBA = (0.75, 0.88, 0.95, 0.12)

# MuJoCo builtin texture per texture family: (builtin, mark, random share, second colour scale, metres per repeat).
_TEXTURE_LOOK = {
    "plaster": ("flat", "random", 0.03, 0.92, 1.0),
    "concrete": ("flat", "random", 0.35, 0.75, 1.0),
    "brick": ("checker", "edge", 0.0, 0.8, 0.5),
    "wood": ("gradient", "random", 0.05, 0.7, 0.8),
    "tile": ("checker", "edge", 0.0, 0.9, 1.2),
    "carpet": ("flat", "random", 0.5, 0.8, 0.5),
    "metal": ("gradient", "none", 0.0, 0.85, 2.0),
    "fabric": ("checker", "random", 0.2, 0.85, 0.2),
    "flat": ("flat", "none", 0.0, 1.0, 1.0),
}


def _f(*values: float) -> str:
    return " ".join(f"{v:.4g}" for v in values)


class _Assets:
    """One texture and material per distinct (texture, colour) in the plan."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self._names: dict[Material, str] = {}

    def material(self, material: Material) -> str:
        if material in self._names:
            return self._names[material]
        name = f"mat{len(self._names)}"
        builtin, mark, random_share, scale, metres = _TEXTURE_LOOK[material.texture]
        rgb1 = material.color
        rgb2 = tuple(c * scale for c in rgb1)
        mark_attrs = f' mark="{mark}" markrgb="{_f(*rgb2)}"' if mark != "none" else ""
        if mark == "random":
            mark_attrs += f' random="{random_share}"'
        self.lines.append(
            f'<texture name="{name}" type="2d" builtin="{builtin}" width="64" height="64" '
            f'rgb1="{_f(*rgb1)}" rgb2="{_f(*rgb2)}"{mark_attrs}/>'
        )
        shine = 0.6 if material.texture == "metal" else 0.1
        self.lines.append(
            f'<material name="{name}" texture="{name}" texrepeat="{_f(1 / metres, 1 / metres)}" '
            f'texuniform="true" specular="{shine}" shininess="{shine}"/>'
        )
        self._names[material] = name
        return name


def _segment_box(a, b, thickness: float, z0: float, z1: float) -> tuple[str, str, str]:
    """pos, size and euler of a box standing on the segment a-b (ends extended to close corners)."""
    (x0, y0), (x1, y1) = a, b
    length = math.hypot(x1 - x0, y1 - y0)
    yaw = math.degrees(math.atan2(y1 - y0, x1 - x0))
    pos = _f((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)
    size = _f(length / 2 + thickness / 2, thickness / 2, (z1 - z0) / 2)
    return pos, size, _f(0, 0, yaw)


def _obstacle_geoms(o: Obstacle, name: str, material: str) -> list[str]:
    """Geoms of one obstacle, in the obstacle's own frame (a body placed at its position and yaw)."""
    sx, sy = o.footprint
    top = o.top
    mat = f'material="{material}"'
    geoms: list[str] = []

    def box(part: str, center, half) -> None:
        geoms.append(f'<geom name="{name}/{part}" type="box" pos="{_f(*center)}" size="{_f(*half)}" {mat}/>')

    def legs(height: float, radius: float) -> None:
        for i, (px, py) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
            x, y = px * (sx / 2 - radius * 2), py * (sy / 2 - radius * 2)
            geoms.append(f'<geom name="{name}/leg{i}" type="cylinder" fromto="{_f(x, y, 0, x, y, height)}" '
                         f'size="{radius:.4g}" {mat}/>')

    if o.type == "chair":
        seat = min(0.47, top * 0.45)
        legs(seat, 0.015)
        box("seat", (0, 0, seat), (sx / 2, sy / 2, 0.03))
        box("back", (-sx / 2 + 0.03, 0, (seat + top) / 2), (0.03, sy / 2, (top - seat) / 2))
    elif o.type == "table":
        legs(top, 0.025)
        box("top", (0, 0, top - 0.02), (sx / 2, sy / 2, 0.02))
    elif o.type == "pillar":
        geoms.append(f'<geom name="{name}/body" type="cylinder" fromto="0 0 0 0 0 {top:.4g}" '
                     f'size="{sx / 2:.4g}" {mat}/>')
    elif o.type == "person":
        radius = min(sx, sy) / 2
        geoms.append(f'<geom name="{name}/body" type="capsule" fromto="0 0 {radius:.4g} 0 0 {top - 0.45:.4g}" '
                     f'size="{radius:.4g}" {mat}/>')
        geoms.append(f'<geom name="{name}/head" type="sphere" pos="0 0 {top - 0.12:.4g}" size="0.12" {mat}/>')
    else:  # shelf, box: solid
        box("body", (0, 0, top / 2), (sx / 2, sy / 2, top / 2))
    return geoms


def build_mjcf(plan: FloorPlan, drone: DroneParams, image_width: int, image_height: int,
               physics_dt: float) -> str:
    """The MJCF of ``plan`` with the drone (free body, hull, front camera, IMU) at the origin."""
    assets = _Assets()
    xmin, ymin, xmax, ymax = plan.bounds()
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    hx, hy = (xmax - xmin) / 2 + 1, (ymax - ymin) / 2 + 1
    h = plan.ceiling_height
    world: list[str] = [
        f'<geom name="floor:0" type="plane" pos="{_f(cx, cy, 0)}" size="{_f(hx, hy, 1)}" '
        f'material="{assets.material(plan.floor)}"/>',
        f'<geom name="ceiling:0" type="box" pos="{_f(cx, cy, h + 0.05)}" size="{_f(hx, hy, 0.05)}" '
        f'material="{assets.material(plan.ceiling)}"/>',
    ]
    n = 0
    for wall in plan.walls:
        mat = assets.material(wall.material)
        for a, b in wall.segments():
            pos, size, euler = _segment_box(a, b, wall.thickness, 0, wall.height or h)
            world.append(f'<geom name="wall:{n}" type="box" pos="{pos}" size="{size}" euler="{euler}" '
                         f'material="{mat}"/>')
            n += 1
    frame_mat = assets.material(Material("metal", (0.35, 0.35, 0.38)))
    n = 0
    for pane in plan.glass:
        for a, b in pane.segments():
            pos, size, euler = _segment_box(a, b, pane.thickness, 0, pane.height)
            world.append(f'<geom name="glass:{n}" type="box" pos="{pos}" size="{size}" euler="{euler}" '
                         f'rgba="{_f(*GLASS_RGBA)}"/>')
            if pane.frame:
                for end, p in enumerate((a, b)):
                    world.append(f'<geom name="frame:{n}/post{end}" type="box" pos="{_f(p[0], p[1], pane.height / 2)}" '
                                 f'size="{_f(0.03, 0.03, pane.height / 2)}" material="{frame_mat}"/>')
                pos, size, euler = _segment_box(a, b, 0.06, pane.height - 0.06, pane.height)
                world.append(f'<geom name="frame:{n}/top" type="box" pos="{pos}" size="{size}" euler="{euler}" '
                             f'material="{frame_mat}"/>')
            n += 1
    bodies: list[str] = []
    for i, o in enumerate(plan.obstacles):
        geoms = _obstacle_geoms(o, f"{o.type}:{i}", assets.material(o.material))
        bodies.append(f'<body name="obstacle{i}" pos="{_f(o.at[0], o.at[1], 0)}" euler="{_f(0, 0, o.yaw)}">'
                      + "".join(geoms) + "</body>")
    lights = [
        f'<light pos="{_f(*l.at)}" dir="0 0 -1" directional="false" castshadow="false" '
        f'diffuse="{_f(l.intensity, l.intensity, l.intensity)}" attenuation="1 0.05 0.01"/>'
        for l in plan.lights
    ]
    lx, ly, lz = (s / 2 for s in drone.hull_size_m)
    drone_xml = f"""
    <body name="{DRONE_BODY}" pos="0 0 {lz:.4g}">
      <freejoint/>
      <geom name="{HULL_GEOM}" type="box" size="{_f(lx, ly, lz)}" mass="{drone.mass_kg:.4g}" group="3"
            rgba="0.9 0.4 0.1 1" friction="0.3 0.005 0.0001"/>
      <site name="imu" pos="0 0 0"/>
      <camera name="{FRONT_CAMERA}" pos="{_f(lx + 0.01, 0, 0.02)}" xyaxes="0 -1 0 0 0 1"
              fovy="{FRONT_CAMERA_FOVY_DEG:.4g}"/>
    </body>"""
    return f"""<mujoco model={quoteattr(plan.name)}>
  <compiler angle="degree"/>
  <option timestep="{physics_dt:.6g}" integrator="implicitfast"/>
  <visual>
    <global offwidth="{image_width}" offheight="{image_height}"/>
    <quality offsamples="0" shadowsize="0" numslices="10" numstacks="4" numquads="1"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.25 0.25 0.25" specular="0 0 0"/>
  </visual>
  <asset>
    {"".join(assets.lines)}
  </asset>
  <worldbody>
    {"".join(world)}
    {"".join(bodies)}
    {"".join(lights)}
    {drone_xml}
  </worldbody>
  <sensor>
    <accelerometer name="accelerometer" site="imu"/>
    <gyro name="gyro" site="imu"/>
  </sensor>
</mujoco>"""
