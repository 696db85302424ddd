"""The drone keyboard teleoperator (``--teleop.type=drone_keyboard``), like LeRobot's keyboard
teleop but for the four velocities of DESIGN.md's action, with take-off, land and emergency keys.

Held keys set velocities (``speed`` etc. of the maxima); w/s x.vel, a/d y.vel, i/k z.vel, j/l
yaw.vel. A press of t, h or space adds ``flight.takeoff`` / ``flight.land`` / ``flight.emergency``
= 1.0 to that one action, which the ardrone robot acts on. None of these keys is one of LeRobot's
recording keys (arrows, Esc, n, r, q).

Safety pilot: ``in_control`` says whether the pilot is flying or has left it to an autopilot. Any
velocity key takes control; c toggles it (hand back, or take without moving). An autopilot step
(``lerobot-crash record``) flies its own action while ``in_control`` is False and passes the flight
keys through either way. ``get_teleop_events()`` reports it as LeRobot's ``IS_INTERVENTION``.
"""

from __future__ import annotations

import logging
import time
from typing import Any

from lerobot.lerobot_types import RobotAction
from lerobot.teleoperators.teleoperator import Teleoperator
from lerobot.teleoperators.utils import TeleopEvents
from lerobot.utils.decorators import check_if_already_connected, check_if_not_connected

from lerobot_crash.robots.ardrone.config_ardrone import EMERGENCY, LAND, TAKEOFF
from lerobot_crash.teleoperators.drone_keyboard.configuration_drone_keyboard import DroneKeyboardTeleopConfig
from lerobot_crash.teleoperators.drone_keyboard.key_sources import KeySource, open_key_source

logger = logging.getLogger(__name__)

ACTION_KEYS = ("x.vel", "y.vel", "z.vel", "yaw.vel")
# key -> (action key, sign)
VELOCITY_KEYS = {
    "w": ("x.vel", 1.0), "s": ("x.vel", -1.0),
    "a": ("y.vel", 1.0), "d": ("y.vel", -1.0),
    "i": ("z.vel", 1.0), "k": ("z.vel", -1.0),
    "j": ("yaw.vel", 1.0), "l": ("yaw.vel", -1.0),
}
# key -> flight command, by priority (emergency first)
COMMAND_KEYS = {"space": EMERGENCY, "h": LAND, "t": TAKEOFF}
CONTROL_KEY = "c"


class DroneKeyboardTeleop(Teleoperator):
    config_class = DroneKeyboardTeleopConfig
    name = "drone_keyboard"

    def __init__(self, config: DroneKeyboardTeleopConfig):
        super().__init__(config)
        self.config = config
        self._source: KeySource | None = None
        self._pressed_at: dict[str, float] = {}  # held keys and when they were last pressed
        self._in_control = config.start_in_control

    @property
    def action_features(self) -> dict:
        return dict.fromkeys(ACTION_KEYS, float)

    @property
    def feedback_features(self) -> dict:
        return {}

    @property
    def is_connected(self) -> bool:
        return self._source is not None

    @property
    def is_calibrated(self) -> bool:
        return True

    @property
    def in_control(self) -> bool:
        """True while the pilot flies; False while the drone is left to an autopilot."""
        return self._in_control

    @check_if_already_connected
    def connect(self, calibrate: bool = True) -> None:
        c = self.config
        source = open_key_source(c.key_source, c.key_script, c.tty)
        source.start()
        self._source = source
        logger.info("%s: keys from %s. w/s a/d i/k j/l fly, t take off, h land, space EMERGENCY, c control",
                    self, type(source).__name__)

    def calibrate(self) -> None:
        pass

    def configure(self) -> None:
        pass

    def _speed(self, axis: str) -> float:
        c = self.config
        return {"z.vel": c.vertical_speed, "yaw.vel": c.yaw_speed}.get(axis, c.speed)

    @check_if_not_connected
    def get_action(self) -> RobotAction:
        now = time.monotonic()
        commands = set()
        for key, pressed in self._source.events():
            if not pressed:
                self._pressed_at.pop(key, None)
                continue
            if key in COMMAND_KEYS:
                commands.add(COMMAND_KEYS[key])
            elif key == CONTROL_KEY:
                self._set_control(not self._in_control)
            elif key in VELOCITY_KEYS:
                self._pressed_at[key] = now
                if not self._in_control:
                    self._set_control(True)
        if not self._source.reports_releases:
            hold = self.config.terminal_hold_s
            self._pressed_at = {k: t for k, t in self._pressed_at.items() if now - t <= hold}
        action = dict.fromkeys(ACTION_KEYS, 0.0)
        for key in self._pressed_at:
            axis, sign = VELOCITY_KEYS[key]
            action[axis] += sign * self._speed(axis)
        for command in COMMAND_KEYS.values():
            if command in commands:
                action[command] = 1.0
                break
        return action

    def _set_control(self, on: bool) -> None:
        self._in_control = on
        logger.info("pilot %s control", "takes" if on else "hands back")

    def get_teleop_events(self) -> dict[TeleopEvents, bool]:
        return {TeleopEvents.IS_INTERVENTION: self._in_control, TeleopEvents.TERMINATE_EPISODE: False,
                TeleopEvents.SUCCESS: False, TeleopEvents.RERECORD_EPISODE: False}

    def send_feedback(self, feedback: dict[str, Any]) -> None:
        pass

    @check_if_not_connected
    def disconnect(self) -> None:
        self._source.stop()
        self._source = None
