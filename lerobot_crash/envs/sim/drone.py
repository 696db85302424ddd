"""The simulated AR.Drone 2.0: its parameters, on-board controller and sensor models.

The controller turns DESIGN.md's action (four fractions in [-1, 1] of the drone's maxima, body
frame, REP-103) into the force and torque that a quadrotor's rotors would produce, the way the
AR.Drone's firmware does: horizontal velocity commands become a tilt (limited to ``max_tilt_rad``)
tracked by an attitude loop, vertical speed commands move an altitude set-point held by the
ultrasound loop, yaw commands set a yaw rate. A zero command hovers on the drone's own velocity
estimate, so like the real drone it drifts slowly as its optical-flow odometry does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GRAVITY = 9.81
# Most vertical acceleration (m/s^2) the altitude loop asks of the rotors: a gentle climb or descent.
MAX_VERTICAL_ACCELERATION = 3.0


@dataclass(frozen=True)
class DroneParams:
    # AR.Drone 2.0 with the indoor hull: 420 g, about 52 x 45 cm, hull about 12 cm tall.
    mass_kg: float = 0.42
    hull_size_m: tuple[float, float, float] = (0.52, 0.45, 0.12)
    # Firmware defaults: euler_angle_max 12 deg (as the issue asks), control_vz_max 700 mm/s,
    # control_yaw 100 deg/s.
    max_tilt_rad: float = math.radians(12)
    max_vertical_speed: float = 0.7
    max_yaw_rate: float = math.radians(100)
    # Altitude the drone climbs to on take-off and holds when the vertical command is zero.
    flying_height_m: float = 1.0
    # Linear air drag of the hull (1/s): at full tilt the drone settles at g*tan(12 deg)/0.7 = 3 m/s,
    # the AR.Drone's indoor top speed.
    drag_per_s: float = 0.7
    # Horizontal velocity loop gain (1/s): about 0.5 s to reach a new speed, the drone's felt lag.
    velocity_gain_per_s: float = 2.0
    # Attitude loop natural frequency (Hz) and damping: tilt settles in about 0.2 s.
    attitude_bandwidth_hz: float = 3.0
    attitude_damping: float = 0.9
    # Yaw-rate loop time constant (s).
    yaw_time_constant_s: float = 0.1
    # Most torque the rotors can give (N m): a hard hit can overpower it and flip the drone.
    max_torque_nm: float = 0.06
    # Altitude loop: natural frequency (Hz) of the ultrasound height hold.
    altitude_bandwidth_hz: float = 1.0
    # 5-minute battery: the paper's flight time.
    battery_life_s: float = 300.0

    @property
    def max_speed(self) -> float:
        """Horizontal speed (m/s) at which drag balances full tilt: what a command of 1 asks for."""
        return GRAVITY * math.tan(self.max_tilt_rad) / self.drag_per_s


@dataclass(frozen=True)
class SensorNoise:
    # MEMS accelerometer white noise (m/s^2) and constant per-flight bias (m/s^2, std).
    accelerometer_std: float = 0.08
    accelerometer_bias_std: float = 0.05
    # Optical-flow velocity: white noise (m/s), scale error (fraction, std), and a bias that wanders
    # (std in m/s) and forgets itself over a correlation time (s) as the floor's texture changes:
    # tens of centimetres of position error per minute of dead-reckoning, a slow drift in hover.
    velocity_std: float = 0.02
    velocity_scale_std: float = 0.03
    velocity_bias_std: float = 0.04
    velocity_bias_time_s: float = 20.0
    # Yaw-gyro bias (rad/s, std per flight): the yaw-rate loop holds the biased rate, so the true
    # heading turns slowly while the estimate does not, and open-loop straight lines curve.
    gyro_bias_std: float = math.radians(0.3)
    # Further heading drift of the estimate (rad per sqrt(s)).
    yaw_drift_walk: float = math.radians(0.3)


def rotation_from_quat(q: np.ndarray) -> np.ndarray:
    """3x3 body-to-world rotation from MuJoCo's (w, x, y, z) quaternion."""
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def euler_from_rotation(r: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) in rad, ZYX convention, of a body-to-world rotation."""
    roll = math.atan2(r[2, 1], r[2, 2])
    pitch = -math.asin(max(-1.0, min(1.0, r[2, 0])))
    yaw = math.atan2(r[1, 0], r[0, 0])
    return roll, pitch, yaw


class FlightController:
    """The AR.Drone's on-board loops: action (4,) in [-1, 1] -> world force (3,) and torque (3,)."""

    def __init__(self, params: DroneParams, inertia: np.ndarray):
        self.params = params
        self.inertia = inertia
        # Where the altitude loop is headed (m), and the set-point that moves toward it.
        self.altitude_goal = params.flying_height_m
        self.altitude_target = params.flying_height_m
        wn = 2 * math.pi * params.attitude_bandwidth_hz
        self._kp_att = wn * wn
        self._kd_att = 2 * params.attitude_damping * wn
        self._k_yaw = 1.0 / params.yaw_time_constant_s
        wz = 2 * math.pi * params.altitude_bandwidth_hz
        self._kp_z = wz * wz
        self._kd_z = 2 * 0.9 * wz

    def control(self, action: np.ndarray, rotation: np.ndarray, angular_velocity_body: np.ndarray,
                velocity_world: np.ndarray, velocity_estimate_body: np.ndarray, gyro_bias: float,
                altitude: float, dt: float, ceiling_m: float, landing: bool = False,
                ) -> tuple[np.ndarray, np.ndarray]:
        p = self.params
        roll, pitch, _ = euler_from_rotation(rotation)
        # Velocity loop in the heading frame (level body axes), on the drone's own estimate.
        v_fwd, v_left = velocity_estimate_body[0], velocity_estimate_body[1]
        want_fwd, want_left = action[0] * p.max_speed, action[1] * p.max_speed
        acc_fwd = p.drag_per_s * want_fwd + p.velocity_gain_per_s * (want_fwd - v_fwd)
        acc_left = p.drag_per_s * want_left + p.velocity_gain_per_s * (want_left - v_left)
        pitch_target = max(-p.max_tilt_rad, min(p.max_tilt_rad, math.atan2(acc_fwd, GRAVITY)))
        roll_target = max(-p.max_tilt_rad, min(p.max_tilt_rad, -math.atan2(acc_left, GRAVITY)))
        yaw_rate_target = action[3] * p.max_yaw_rate
        # Attitude loop: torques in the body frame, limited to what the rotors can give.
        w = angular_velocity_body
        torque_body = self.inertia * np.array([
            self._kp_att * (roll_target - roll) - self._kd_att * w[0],
            self._kp_att * (pitch_target - pitch) - self._kd_att * w[1],
            self._k_yaw * (yaw_rate_target - (w[2] + gyro_bias)),
        ])
        torque_body = np.clip(torque_body, -p.max_torque_nm, p.max_torque_nm)
        # Altitude loop: the set-point moves with the vertical speed command.
        # Take-off climbs (and the set-point moves) no faster than the vertical speed limit; in
        # flight the drone keeps 30 cm off the floor and the ceiling, landing goes down to the floor.
        step = p.max_vertical_speed * dt
        if landing:
            self.altitude_goal = 0.0
        else:
            self.altitude_goal = min(max(self.altitude_goal + action[2] * step, 0.3), ceiling_m - 0.3)
        climb = min(max(self.altitude_goal - self.altitude_target, -step), step)
        self.altitude_target += climb
        vz_target = climb / dt
        acc_up = self._kp_z * (self.altitude_target - altitude) + self._kd_z * (vz_target - velocity_world[2])
        acc_up = min(max(acc_up, -MAX_VERTICAL_ACCELERATION), MAX_VERTICAL_ACCELERATION)
        tilt_cos = max(0.5, rotation[2, 2])
        thrust = p.mass_kg * max(0.0, GRAVITY + acc_up) / tilt_cos
        force_world = rotation[:, 2] * thrust
        # Air drag on the hull.
        force_world[0] -= p.mass_kg * p.drag_per_s * velocity_world[0]
        force_world[1] -= p.mass_kg * p.drag_per_s * velocity_world[1]
        return force_world, rotation @ torque_body


class VelocityOdometry:
    """The drone's body-frame velocity estimate (optical flow + IMU): noisy, scaled, slowly biased."""

    def __init__(self, noise: SensorNoise, rng: np.random.Generator):
        self.noise = noise
        self.rng = rng
        self.scale = 1.0 + rng.normal(0.0, noise.velocity_scale_std, size=3)
        self.bias = np.zeros(3)
        self.gyro_bias = rng.normal(0.0, noise.gyro_bias_std)
        self.yaw_drift = 0.0

    def update(self, velocity_body: np.ndarray, dt: float) -> np.ndarray:
        # Ornstein-Uhlenbeck: stationary std velocity_bias_std, correlation time velocity_bias_time_s.
        tau = self.noise.velocity_bias_time_s
        self.bias += (-self.bias * dt / tau
                      + self.rng.normal(0.0, self.noise.velocity_bias_std * math.sqrt(2 * dt / tau), size=3))
        self.yaw_drift += self.gyro_bias * dt + self.rng.normal(0.0, self.noise.yaw_drift_walk * math.sqrt(dt))
        return velocity_body * self.scale + self.bias + self.rng.normal(0.0, self.noise.velocity_std, size=3)
