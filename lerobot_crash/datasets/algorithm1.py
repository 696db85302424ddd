"""The paper's data-collection policy (section III-B, Algorithm 1), as a small state machine.

Take off; choose a random direction; fly straight until a collision, detected from the
accelerometer; back off and return to the start position; choose again; stop when the drone cannot
recover. It sees only what the drone reports (``observation.state``, DESIGN.md's order) and answers
with DESIGN.md's action, so the same object drives the simulator in ``lerobot-crash collect`` and a
real or virtual AR.Drone inside LeRobot's ``record()`` loop.

Phases, in the order a crash goes through them::

    take_off -> turn -> straight ... straight -> collided -> back_off -> return -> turn -> ...
                                                             (any phase) -> done

A trajectory is the ``straight`` frames of one run plus its ``collided`` frame.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from lerobot_crash.datasets.features import STATE_INDEX
from lerobot_crash.datasets.labels import LabelingConfig, is_collision
from lerobot_crash.datasets.localizer import DeadReckoning, Localizer


# Below this horizontal specific force (m/s^2, about the hover noise and drag) no direction is read
# from the accelerometer.
MIN_PUSH_M_S2 = 0.5


class Phase(enum.StrEnum):
    TAKE_OFF = "take_off"
    TURN = "turn"
    STRAIGHT = "straight"
    COLLIDED = "collided"
    BACK_OFF = "back_off"
    RETURN = "return"
    DONE = "done"


@dataclass(frozen=True)
class Algorithm1Config:
    # Forward command of a straight run: a third of the AR.Drone's 3 m/s top speed, 1 m/s.
    cruise: float = 1 / 3
    # Horizontal speed (m/s) of a command of 1: the AR.Drone's top speed at its 12 deg tilt limit.
    max_speed_m_s: float = 3.0
    # Yaw command per radian of heading error: full turn rate beyond 38 deg off.
    turn_gain: float = 1.5
    # A turn is finished within this heading error (rad): 3 deg.
    turn_tolerance_rad: float = math.radians(3)
    # Largest yaw command while holding the heading on a straight run.
    heading_hold_max: float = 0.2
    # Command (0.6 m/s) and duration (s) of the back-off after a hit, along the jolt's direction:
    # the accelerometer's horizontal reading points away from what was hit.
    back_off: float = 0.2
    back_off_s: float = 1.0
    # Return to the start: speed command (1/s) per metre of position error, capped at 1.5 m/s; the
    # velocity loop's bias (the odometry's, a few cm/s) leaves a few centimetres of error.
    return_gain_per_s: float = 1.5
    return_speed: float = 0.5
    # Algorithm 1's epsilon (m): back at the start, about half a hull length.
    position_tolerance_m: float = 0.3
    # Take-off is over above this altitude (m); the drone climbs to 1 m.
    take_off_altitude_m: float = 0.7
    # A turn not done after this long (s) is held by something (a half turn takes about 2.5 s at
    # 100 deg/s): back off from it and start again there.
    max_turn_s: float = 4.0
    # A straight run with no collision after this long (s) is abandoned (an open door, a long hall).
    max_straight_s: float = 60.0
    # A return that has not reached the start after this long (s), or that hits something on the
    # way, gives up: the place where it is becomes the start.
    max_return_s: float = 20.0
    # Cannot recover: tilted beyond this (rad), on the floor (below this altitude, m), or the
    # battery (percent) too low for another run.
    flipped_tilt_rad: float = math.radians(60)
    floor_altitude_m: float = 0.2
    min_battery_pct: float = 5.0


class Step(NamedTuple):
    action: np.ndarray  # float32 (4,): x.vel, y.vel, z.vel, yaw.vel
    phase: Phase


class Algorithm1:
    """One drone's data-collection autopilot. Call ``step`` once per frame with the latest state."""

    def __init__(self, config: Algorithm1Config | None = None, labeling: LabelingConfig | None = None,
                 localizer: Localizer | None = None, seed: int = 0):
        self.config = config or Algorithm1Config()
        self.collision_threshold = (labeling or LabelingConfig()).collision_threshold
        self.localizer = localizer or DeadReckoning()
        self._rng = np.random.default_rng(seed)
        self.phase = Phase.TAKE_OFF
        self.heading = 0.0
        self.pose = (0.0, 0.0, 0.0)  # the localizer's (x, y, yaw)
        self._phase_s = 0.0
        # What happened, for the caller's counters: straight runs that hit something, runs abandoned,
        # and restarts from where the drone was (a return or a turn blocked, or too long).
        self.crashes = 0
        self.abandoned_runs = 0
        self.restarts = 0
        self._away = (-1.0, 0.0)  # back-off direction, body frame
        self._restart_here = False

    def reset(self) -> None:
        """A new flight: the drone is on the floor (or hovering) at a new place."""
        self.phase = Phase.TAKE_OFF
        self._phase_s = 0.0

    def step(self, state: np.ndarray, dt: float) -> Step:
        state = np.asarray(state, dtype=np.float64)
        c = self.config
        if self.phase is Phase.TAKE_OFF:
            if state[STATE_INDEX["z.pos"]] < c.take_off_altitude_m:
                return self._out(0.0, 0.0, 0.0, dt)
            self.localizer.reset(state)
            self._choose_direction()
        elif self.phase is not Phase.DONE and self._cannot_recover(state):
            self._enter(Phase.DONE)
        if self.phase is Phase.DONE:
            return self._out(0.0, 0.0, 0.0, dt)

        self.pose = self.localizer.update(state, dt)
        error = math.remainder(self.heading - self.pose[2], 2 * math.pi)
        hold = float(np.clip(c.turn_gain * error, -c.heading_hold_max, c.heading_hold_max))
        hit = is_collision(state, self.collision_threshold)

        if hit and self.phase is Phase.STRAIGHT:
            self.crashes += 1
            self._back_off_from(state, Phase.COLLIDED)
        elif hit and self.phase in (Phase.TURN, Phase.RETURN):
            # Something is in the way of the turn or of the way home: get off it and start again
            # from there.
            self.restarts += 1
            self._restart_here = True
            self._back_off_from(state, Phase.BACK_OFF)
        elif self.phase is Phase.COLLIDED:
            self._enter(Phase.BACK_OFF)

        if self.phase is Phase.TURN and abs(error) > c.turn_tolerance_rad and self._phase_s >= c.max_turn_s:
            self.restarts += 1
            self._restart_here = True
            self._back_off_from(state, Phase.BACK_OFF)
        if self.phase is Phase.TURN:
            if abs(error) > c.turn_tolerance_rad:
                return self._out(0.0, 0.0, c.turn_gain * error, dt)
            self._enter(Phase.STRAIGHT)
        if self.phase is Phase.STRAIGHT:
            if self._phase_s < c.max_straight_s:
                return self._out(c.cruise, 0.0, hold, dt)
            self.abandoned_runs += 1
            self._enter(Phase.RETURN)
        if self.phase in (Phase.COLLIDED, Phase.BACK_OFF):
            if self.phase is Phase.COLLIDED or self._phase_s < c.back_off_s:
                return self._out(c.back_off * self._away[0], c.back_off * self._away[1], hold, dt)
            self._enter(Phase.RETURN)

        # Phase.RETURN: fly the position error back to zero, holding the heading.
        x, y, yaw = self.pose
        distance = math.hypot(x, y)
        arrived = distance <= c.position_tolerance_m
        if self._phase_s >= c.max_return_s and not arrived:
            self.restarts += 1
            self._restart_here = True
        if arrived or self._restart_here:
            if self._restart_here:
                self.localizer.reset(state)
                self._restart_here = False
            self._choose_direction()
            return self._out(0.0, 0.0, c.turn_gain * math.remainder(self.heading - yaw, 2 * math.pi), dt)
        wanted = min(c.return_gain_per_s * distance, c.return_speed * c.max_speed_m_s) / c.max_speed_m_s
        # The way home in the body frame: (-x, -y) turned by -yaw.
        forward = (-x * math.cos(yaw) - y * math.sin(yaw)) / distance
        left = (x * math.sin(yaw) - y * math.cos(yaw)) / distance
        return self._out(wanted * forward, wanted * left, hold, dt)

    # -- helpers ---------------------------------------------------------------------------------

    def _cannot_recover(self, state: np.ndarray) -> bool:
        c = self.config
        roll, pitch = state[STATE_INDEX["roll.pos"]], state[STATE_INDEX["pitch.pos"]]
        tilt = math.acos(max(-1.0, min(1.0, math.cos(roll) * math.cos(pitch))))
        return (tilt > c.flipped_tilt_rad or state[STATE_INDEX["z.pos"]] < c.floor_altitude_m
                or state[STATE_INDEX["battery.pct"]] < c.min_battery_pct)

    def _back_off_from(self, state: np.ndarray, phase: Phase) -> None:
        """Back off along the horizontal specific force: what pushes the drone pushes it away from
        the obstacle (straight back when the reading is too weak to tell)."""
        push = np.array([state[STATE_INDEX["x.acc"]], state[STATE_INDEX["y.acc"]]])
        norm = float(np.linalg.norm(push))
        self._away = tuple(push / norm) if norm >= MIN_PUSH_M_S2 else (-1.0, 0.0)
        self._enter(phase)

    def _choose_direction(self) -> None:
        self.heading = float(self._rng.uniform(-math.pi, math.pi))
        self._enter(Phase.TURN)

    def _enter(self, phase: Phase) -> None:
        self.phase = phase
        self._phase_s = 0.0

    def _out(self, forward: float, left: float, turn: float, dt: float) -> Step:
        self._phase_s += dt
        action = np.clip(np.array([forward, left, 0.0, turn], dtype=np.float32), -1.0, 1.0)
        return Step(action, self.phase)
