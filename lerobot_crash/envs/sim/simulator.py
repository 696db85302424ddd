"""A simulated AR.Drone 2.0 flying through a floor plan, in MuJoCo.

Deterministic: the same plan, pose, seed and commands give the same frames and states.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from lerobot_crash.envs.sim import gl

gl.choose_backend()

import mujoco  # noqa: E402  (after the GL backend is chosen)

from lerobot_crash.envs.sim.drone import (  # noqa: E402
    GRAVITY,
    DroneParams,
    FlightController,
    SensorNoise,
    VelocityOdometry,
    euler_from_rotation,
)
from lerobot_crash.envs.sim.floorplan import FloorPlan, StartPose  # noqa: E402
from lerobot_crash.envs.sim.scene import DRONE_BODY, FRONT_CAMERA, HULL_GEOM, build_mjcf  # noqa: E402

# DESIGN.md's observation.state, in order.
STATE_NAMES = ("x.vel", "y.vel", "z.vel", "roll.pos", "pitch.pos", "yaw.pos", "z.pos",
               "x.acc", "y.acc", "z.acc", "battery.pct")
ACTION_NAMES = ("x.vel", "y.vel", "z.vel", "yaw.vel")

# A tilt beyond this (rad) is a flip: the AR.Drone's firmware cuts the motors ("cannot recover").
FLIP_TILT_RAD = math.radians(70)
# Camera clip planes (m).
NEAR_CLIP_M = 0.01
FAR_CLIP_M = 100.0
# Below this altitude (m) while flying, the drone has been knocked to the floor.
FLOOR_ALTITUDE_M = 0.2


@dataclass(frozen=True)
class SimConfig:
    # Rendered front-camera size (16:9); small by default for speed, 640 x 360 like the drone.
    image_width: int = 128
    image_height: int = 72
    # Physics step (s): 200 Hz, the rate of the AR.Drone's own control loop and full navdata.
    physics_dt: float = 0.005
    # Seed of the sensor noise (accelerometer, odometry drift).
    seed: int = 0
    noise: SensorNoise = field(default_factory=SensorNoise)


@dataclass(frozen=True)
class Collision:
    surface: str  # what was hit: wall, glass, frame, chair, table, shelf, pillar, person, box, floor, ceiling
    geom: str
    time_s: float
    position: tuple[float, float, float]  # where the drone was (world, m)


@dataclass(frozen=True)
class StepInfo:
    collision: Collision | None  # first contact during the step, if any
    distance_m: float  # path length flown during the step


@dataclass(frozen=True)
class DroneState:
    time_s: float
    position: np.ndarray  # (3,) world, true
    roll: float
    pitch: float
    yaw: float  # true heading, rad
    yaw_estimate: float  # what the drone believes (gyro drift)
    velocity: np.ndarray  # (3,) body frame, true
    velocity_estimate: np.ndarray  # (3,) body frame, as the drone's odometry reports it
    altitude_m: float
    accelerometer: np.ndarray  # (3,) body, m/s^2, specific force: +9.81 z at rest
    gyro: np.ndarray  # (3,) body, rad/s
    battery_pct: float
    flying: bool


class Simulator:
    """The drone in one world. ``reset`` places it, ``step`` flies a command for a while."""

    def __init__(self, plan: FloorPlan, config: SimConfig | None = None, drone: DroneParams | None = None):
        self.plan = plan
        self.config = config or SimConfig()
        self.drone = drone or DroneParams()
        xml = build_mjcf(plan, self.drone, self.config.image_width, self.config.image_height,
                         self.config.physics_dt)
        self.model = mujoco.MjModel.from_xml_string(xml)
        # MuJoCo's clip planes are fractions of the model's extent: set them in metres, close enough
        # for a camera a few centimetres from a wall and far enough for the longest corridor.
        self.model.vis.map.znear = NEAR_CLIP_M / self.model.stat.extent
        self.model.vis.map.zfar = FAR_CLIP_M / self.model.stat.extent
        self.data = mujoco.MjData(self.model)
        self._body = self.model.body(DRONE_BODY).id
        self._hull = self.model.geom(HULL_GEOM).id
        self._qpos = self.model.jnt_qposadr[self.model.body_jntadr[self._body]]
        self._qvel = self.model.jnt_dofadr[self.model.body_jntadr[self._body]]
        self._acc_adr = self.model.sensor("accelerometer").adr[0]
        self._gyro_adr = self.model.sensor("gyro").adr[0]
        self._surface = [self.model.geom(i).name.split(":")[0] for i in range(self.model.ngeom)]
        self._renderer: mujoco.Renderer | None = None
        self.reset(0)

    # -- episode --------------------------------------------------------------------------------

    def reset(self, pose: int | StartPose = 0, airborne: bool = True, seed: int | None = None) -> None:
        """Place the drone at a start pose (index into the plan's five, or a pose), hovering at its
        flying height (``airborne``) or landed with motors off."""
        start = self.plan.start_poses[pose] if isinstance(pose, int) else pose
        mujoco.mj_resetData(self.model, self.data)
        z = self.drone.flying_height_m if airborne else self.drone.hull_size_m[2] / 2
        yaw = math.radians(start.yaw)
        self.data.qpos[self._qpos:self._qpos + 7] = [start.at[0], start.at[1], z,
                                                     math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
        mujoco.mj_forward(self.model, self.data)
        rng = np.random.default_rng(self.config.seed if seed is None else seed)
        noise = self.config.noise
        self._rng = rng
        self._acc_bias = rng.normal(0.0, noise.accelerometer_bias_std, size=3)
        self._odometry = VelocityOdometry(noise, rng)
        inertia = self.model.body_inertia[self._body].copy()
        self._controller = FlightController(self.drone, inertia)
        self._motors_on = airborne
        self._landing = False
        self._cannot_recover = False
        self._flight_time_s = 0.0
        self._action = np.zeros(4)
        self._velocity_estimate = np.zeros(3)
        self._accelerometer = np.array([0.0, 0.0, GRAVITY])
        self._acc_peak = self._accelerometer.copy()

    def take_off(self) -> None:
        """Motors on, climb to the flying height (AR.Drone REF take-off)."""
        if self._cannot_recover:
            return
        if not self._motors_on:
            self._controller.altitude_target = float(self.data.qpos[self._qpos + 2])
        self._motors_on, self._landing = True, False
        self._controller.altitude_goal = self.drone.flying_height_m

    def land(self) -> None:
        """Descend and stop the motors on the floor (AR.Drone REF land)."""
        self._landing = True

    def set_flight_limits(self, **limits: float) -> None:
        """Change the flight envelope in flight (``max_tilt_rad``, ``max_vertical_speed``,
        ``max_yaw_rate``, ``flying_height_m``, ...: any DroneParams field), as AT*CONFIG does."""
        self.drone = dataclasses.replace(self.drone, **limits)
        self._controller.params = self.drone

    def emergency(self) -> None:
        """Cut the motors at once (AR.Drone emergency): the drone falls."""
        self._motors_on, self._landing = False, False

    # -- stepping -------------------------------------------------------------------------------

    def step(self, action, duration_s: float) -> StepInfo:
        """Fly ``action`` (4 fractions in [-1, 1]: x.vel, y.vel, z.vel, yaw.vel) for ``duration_s``."""
        self._action = np.clip(np.asarray(action, dtype=float).reshape(4), -1.0, 1.0)
        dt = self.model.opt.timestep
        n = max(1, round(duration_s / dt))
        collision: Collision | None = None
        distance = 0.0
        self._acc_peak = None
        d = self.data
        for _ in range(n):
            start = d.qpos[self._qpos:self._qpos + 3].copy()
            self._apply_rotors(dt)
            mujoco.mj_step(self.model, d)
            distance += float(np.linalg.norm(d.qpos[self._qpos:self._qpos + 3] - start))
            self._read_sensors(dt)
            if collision is None:
                collision = self._first_contact()
            self._check_recoverable()
        return StepInfo(collision=collision, distance_m=distance)

    def _apply_rotors(self, dt: float) -> None:
        d = self.data
        xfrc = d.xfrc_applied[self._body]
        if not self._motors_on:
            xfrc[:] = 0.0
            return
        rotation = d.xmat[self._body].reshape(3, 3)
        velocity_world = d.qvel[self._qvel:self._qvel + 3]
        angular_body = d.qvel[self._qvel + 3:self._qvel + 6]  # free joint: angular velocity in body frame
        force, torque = self._controller.control(
            self._action, rotation, angular_body, velocity_world, self._velocity_estimate,
            self._odometry.gyro_bias, float(d.qpos[self._qpos + 2]), dt, self.plan.ceiling_height,
            landing=self._landing)
        xfrc[:3] = force
        xfrc[3:] = torque
        self._flight_time_s += dt
        if self._landing and d.qpos[self._qpos + 2] < self.drone.hull_size_m[2] / 2 + 0.05:
            self._motors_on = self._landing = False

    def _read_sensors(self, dt: float) -> None:
        d = self.data
        noise = self.config.noise
        acc = d.sensordata[self._acc_adr:self._acc_adr + 3]
        self._accelerometer = acc + self._acc_bias + self._rng.normal(0.0, noise.accelerometer_std, size=3)
        # Peak-hold over the step: an impact lasts a few milliseconds and must not fall between frames.
        if self._acc_peak is None or (np.linalg.norm(self._accelerometer - (0, 0, GRAVITY))
                                      > np.linalg.norm(self._acc_peak - (0, 0, GRAVITY))):
            self._acc_peak = self._accelerometer
        rotation = d.xmat[self._body].reshape(3, 3)
        velocity_body = rotation.T @ d.qvel[self._qvel:self._qvel + 3]
        self._velocity_estimate = self._odometry.update(velocity_body, dt)

    def _first_contact(self) -> Collision | None:
        d = self.data
        for i in range(d.ncon):
            c = d.contact[i]
            if self._hull not in (c.geom1, c.geom2):
                continue
            other = c.geom2 if c.geom1 == self._hull else c.geom1
            surface = self._surface[other]
            if surface == "floor" and not self._flying_now():
                continue  # standing on the floor, taking off or touching down
            return Collision(surface=surface, geom=self.model.geom(other).name, time_s=float(d.time),
                             position=tuple(float(v) for v in d.qpos[self._qpos:self._qpos + 3]))
        return None

    def _flying_now(self) -> bool:
        return self._motors_on and not self._landing and self.data.qpos[self._qpos + 2] > FLOOR_ALTITUDE_M

    def _check_recoverable(self) -> None:
        rotation = self.data.xmat[self._body].reshape(3, 3)
        if rotation[2, 2] < math.cos(FLIP_TILT_RAD):
            self._cannot_recover = True
            self._motors_on = False
        elif (self._motors_on and not self._landing and self._flight_time_s > 3.0
              and self.data.qpos[self._qpos + 2] < FLOOR_ALTITUDE_M):
            self._cannot_recover = True

    # -- reading --------------------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    @property
    def cannot_recover(self) -> bool:
        """Flipped, or knocked to the floor: the paper's end of a data-collection run."""
        return self._cannot_recover

    @property
    def flying(self) -> bool:
        return self._motors_on

    def state(self) -> DroneState:
        d = self.data
        rotation = d.xmat[self._body].reshape(3, 3)
        roll, pitch, yaw = euler_from_rotation(rotation)
        position = d.qpos[self._qpos:self._qpos + 3].copy()
        yaw_estimate = math.remainder(yaw + self._odometry.yaw_drift, 2 * math.pi)
        return DroneState(
            time_s=float(d.time),
            position=position,
            roll=roll,
            pitch=pitch,
            yaw=yaw,
            yaw_estimate=yaw_estimate,
            velocity=rotation.T @ d.qvel[self._qvel:self._qvel + 3],
            velocity_estimate=self._velocity_estimate.copy(),
            altitude_m=float(position[2]),
            accelerometer=(self._acc_peak if self._acc_peak is not None else self._accelerometer).copy(),
            gyro=d.sensordata[self._gyro_adr:self._gyro_adr + 3].copy(),
            battery_pct=max(0.0, 100.0 * (1.0 - self._flight_time_s / self.drone.battery_life_s)),
            flying=self._motors_on,
        )

    def observation_state(self) -> np.ndarray:
        """DESIGN.md's ``observation.state`` (11 floats, see STATE_NAMES): what the drone reports.

        Accelerations are the peak of the last step (see ``_read_sensors``)."""
        s = self.state()
        return np.array([*s.velocity_estimate, s.roll, s.pitch, s.yaw_estimate, s.altitude_m,
                         *s.accelerometer, s.battery_pct], dtype=np.float32)

    # -- camera ---------------------------------------------------------------------------------

    def _get_renderer(self) -> mujoco.Renderer:
        if self._renderer is None:
            try:
                self._renderer = mujoco.Renderer(self.model, self.config.image_height, self.config.image_width)
            except Exception as exc:  # mujoco raises plain errors for a missing GL context
                raise gl.RenderingUnavailable(f"{exc}; {gl.APT_HINT}") from exc
        return self._renderer

    def render(self) -> np.ndarray:
        """The front camera image, (H, W, 3) uint8."""
        r = self._get_renderer()
        r.update_scene(self.data, camera=FRONT_CAMERA)
        return r.render().copy()

    def render_depth(self) -> np.ndarray:
        """Metric depth (m) seen by the front camera, (H, W) float32. Glass is transparent to it, as it
        is to the structured-light and stereo sensors that depth networks are trained on."""
        r = self._get_renderer()
        r.enable_depth_rendering()
        try:
            r.update_scene(self.data, camera=FRONT_CAMERA)
            return r.render().astype(np.float32)
        finally:
            r.disable_depth_rendering()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    # -- geometry -------------------------------------------------------------------------------

    def ray_distance(self, origin_xy, heading_rad: float, height_m: float | None = None) -> tuple[float, str]:
        """Distance (m) from a point along a horizontal heading to the first thing in the way, and
        what it is: the geometry's answer to "where does a straight flight end"."""
        z = self.drone.flying_height_m if height_m is None else height_m
        geomid = np.array([-1], dtype=np.int32)
        pnt = np.array([origin_xy[0], origin_xy[1], z], dtype=float)
        vec = np.array([math.cos(heading_rad), math.sin(heading_rad), 0.0])
        dist = mujoco.mj_ray(self.model, self.data, pnt, vec, None, 1, self._body, geomid)
        if geomid[0] < 0:
            return math.inf, ""
        return float(dist), self._surface[geomid[0]]
