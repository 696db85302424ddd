"""The Parrot AR.Drone 2.0 as a LeRobot robot (``--robot.type=ardrone``).

Observation (DESIGN.md): the camera image under the camera's name (``front``) and 11 state floats,
REP-103, SI units. Action: ``x.vel y.vel z.vel yaw.vel``, fractions in [-1, 1] of the configured
maxima, sent as AT*PCMD. Take-off and landing are explicit: ``take_off()`` / ``land()``, the
``flight.takeoff`` / ``flight.land`` / ``flight.emergency`` keys a teleoperator may add to an
action, or ``--robot.takeoff_on_connect=true``.

Safety that holds whatever the control loop does: the command thread (every 30 ms) hovers when no
action has come for ``action_timeout_s``, lands or hovers when navdata has been silent for
``link_timeout_s``, and lands if the main thread has gone; ``disconnect()`` (which LeRobot's
scripts call on exceptions and Ctrl-C) lands first, and so does an exit without it.
"""

from __future__ import annotations

import atexit
import logging
import math
import random
import threading
import time
import weakref
import zlib
from functools import cached_property

import numpy as np
from lerobot.lerobot_types import RobotAction, RobotObservation
from lerobot.robots.robot import Robot
from lerobot.utils.decorators import check_if_already_connected, check_if_not_connected
from lerobot.utils.errors import DeviceNotConnectedError

from lerobot_crash.robots.ardrone.config_ardrone import EMERGENCY, FLIGHT_COMMANDS, LAND, TAKEOFF, ARDroneConfig
from lerobot_crash.robots.ardrone.protocol import at_commands as at
from lerobot_crash.robots.ardrone.protocol import frames
from lerobot_crash.robots.ardrone.protocol.client import ARDroneClient, DroneAddress
from lerobot_crash.robots.ardrone.protocol.navdata import ControlState, DroneState, Navdata, OptionTag, option_mask

logger = logging.getLogger(__name__)

STATE_KEYS = ("x.vel", "y.vel", "z.vel", "roll.pos", "pitch.pos", "yaw.pos", "z.pos",
              "x.acc", "y.acc", "z.acc", "battery.pct")
ACTION_KEYS = ("x.vel", "y.vel", "z.vel", "yaw.vel")

AIRBORNE = (ControlState.FLYING, ControlState.HOVERING, ControlState.GOTO_FIX)
# video:video_codec values of the 2.0 firmware.
VIDEO_CODECS = {"360p": 0x81, "720p": 0x83}
# Altitude error (m) within which the climb to flight_height_m is done, and its gain (per m).
HEIGHT_TOLERANCE_M = 0.08
HEIGHT_GAIN = 1.5
# An image older than this (s) is reported as stale (it is still returned: the loop must go on).
STALE_VIDEO_S = 1.0


def _bool(value: bool) -> str:
    return "TRUE" if value else "FALSE"


def _hex_id(text: str) -> str:
    return f"{zlib.crc32(text.encode()):08x}"


class ARDrone(Robot):
    config_class = ARDroneConfig
    name = "ardrone"

    def __init__(self, config: ARDroneConfig):
        super().__init__(config)
        self.config = config
        self._client: ARDroneClient | None = None
        self._lock = threading.Lock()
        self._action = (0.0, 0.0, 0.0, 0.0)
        self._action_time = -math.inf
        self._acc_peak: tuple[float, float, float] | None = None
        self._acc_last = (0.0, 0.0, frames.STANDARD_GRAVITY)
        self._emergency_target: bool | None = None
        self._emergency_deadline = 0.0
        self._climb_to: float | None = None
        self._climb_deadline = 0.0
        self._link_lost = False
        self._stale_warned = -math.inf
        self._atexit = None
        # One configuration session per connection, in the drone's multi-configuration (2.0 firmware).
        self._config_ids = (f"{random.getrandbits(32):08x}", _hex_id(config.id or "lerobot"),
                            _hex_id("lerobot_crash.ardrone"))

    # -- features ----------------------------------------------------------------------------------

    @cached_property
    def observation_features(self) -> dict[str, type | tuple]:
        return {**dict.fromkeys(STATE_KEYS, float),
                self.config.camera: (self.config.image_height, self.config.image_width, 3)}

    @cached_property
    def action_features(self) -> dict[str, type]:
        return dict.fromkeys(ACTION_KEYS, float)

    @property
    def cameras(self) -> dict:
        """The drone's one camera stream, under its observation key (LeRobot sizes its image writers by it)."""
        return {self.config.camera: None if self._client is None else self._client.video}

    @property
    def is_connected(self) -> bool:
        return self._client is not None

    @property
    def is_calibrated(self) -> bool:
        return True

    # -- connection --------------------------------------------------------------------------------

    @check_if_already_connected
    def connect(self, calibrate: bool = True) -> None:
        """Wake navdata, write the configuration, flat-trim (``calibrate``), start the video; then take
        off if ``takeoff_on_connect``."""
        c = self.config
        address = DroneAddress(c.ip, c.at_port, c.navdata_port, c.video_port, c.control_port)
        client = ARDroneClient(address, video_size=(c.image_width, c.image_height))
        client.commands.before_send = self._guard
        client.navdata.listeners.append(self._on_navdata)
        self._client = client
        try:
            client.open()
            if client.navdata.wait_for(lambda n: True, c.connect_timeout_s) is None:
                raise ConnectionError(
                    f"no navdata from {c.ip}:{c.navdata_port} within {c.connect_timeout_s} s: is this machine "
                    "on the drone's Wi-Fi (or `lerobot-crash virtual-drone` running, with these ports)?")
            self.configure()
            if calibrate:
                self.calibrate()
            client.start_video()
            if client.video.wait_for_image(c.connect_timeout_s) is None:
                raise ConnectionError(f"no decodable video from {c.ip}:{c.video_port} within "
                                      f"{c.connect_timeout_s} s")
            ref = weakref.ref(self)
            self._atexit = lambda: (r := ref()) is not None and r.is_connected and r.disconnect()
            atexit.register(self._atexit)
            logger.info("%s connected to %s", self, c.ip)
            if c.takeoff_on_connect:
                self.take_off()
        except BaseException:
            self._close()
            raise

    def configure(self) -> None:
        """Write the configuration with AT*CONFIG (acknowledged one by one), wait for navdata in the
        mode asked, and check the drone's configuration dump."""
        c = self.config
        client = self._require_client()
        session, profile, application = self._config_ids
        settings = [
            ("custom:session_id", session),
            ("custom:profile_id", profile),
            ("custom:application_id", application),
            ("general:navdata_demo", _bool(c.navdata_demo)),
            ("general:navdata_options", str(option_mask(OptionTag.DEMO, OptionTag.TIME, OptionTag.PHYS_MEASURES))),
            ("control:outdoor", _bool(c.outdoor)),
            ("control:flight_without_shell", _bool(c.outdoor_hull)),
            ("control:euler_angle_max", f"{math.radians(c.max_tilt_deg):.6f}"),
            ("control:control_vz_max", str(round(c.max_vertical_speed * 1000))),
            ("control:control_yaw", f"{math.radians(c.max_yaw_rate_deg):.6f}"),
            ("control:altitude_max", str(round(c.max_altitude_m * 1000))),
            ("video:video_codec", str(VIDEO_CODECS[c.video_resolution])),
            ("video:video_channel", "0" if c.camera == "front" else "1"),
        ]
        for key, value in settings:
            if not client.configure(key, value, self._config_ids):
                raise ConnectionError(f"the drone did not acknowledge {key}={value} (AT*CONFIG)")
        demo = DroneState.NAVDATA_DEMO

        def in_mode(n: Navdata) -> bool:
            return (not n.state & DroneState.NAVDATA_BOOTSTRAP and n.demo is not None
                    and bool(n.state & demo) == c.navdata_demo)

        if client.navdata.wait_for(in_mode, c.connect_timeout_s) is None:
            raise ConnectionError("the drone acknowledged its configuration but sends no navdata in "
                                  f"{'demo' if c.navdata_demo else 'full'} mode")
        dump = client.read_configuration()
        for key, value in settings:
            if not _same_setting(dump.get(key), value):
                logger.warning("the drone reports %s = %s, not the %s asked for", key, dump.get(key), value)

    def calibrate(self) -> None:
        """Flat trim (AT*FTRIM): the drone must stand on a level floor. Skipped in flight."""
        client = self._require_client()
        navdata = client.navdata.latest
        if navdata is not None and navdata.state & DroneState.FLYING:
            logger.warning("not flat-trimming: the drone is flying")
            return
        client.commands.send_once(at.ftrim())

    def calibrate_magnetometer(self) -> None:
        """AT*CALIB of the magnetometer: in flight only, the drone turns a full circle."""
        self._require_client().commands.send_once(at.calib(at.CALIB_MAGNETOMETER))

    # -- flight ------------------------------------------------------------------------------------

    @property
    def navdata(self) -> Navdata | None:
        """The newest navdata packet (drone frame and units)."""
        return None if self._client is None else self._client.navdata.latest

    @property
    def airborne(self) -> bool:
        navdata = self.navdata
        return navdata is not None and navdata.control_state in AIRBORNE

    def take_off(self, wait: bool = True) -> None:
        """Clear an emergency if there is one, take off, and climb to ``flight_height_m``. With
        ``wait``, return when the drone reports that it flies (raises ``RuntimeError`` otherwise)."""
        client = self._require_client()
        navdata = client.navdata.latest
        if client.commands.fly and self.airborne:
            return
        if navdata is not None and navdata.state & DroneState.EMERGENCY:
            self._request_emergency(False)
            if wait and client.navdata.wait_for(lambda n: not n.state & DroneState.EMERGENCY, 2.0) is None:
                raise RuntimeError("the drone stays in emergency: it cannot take off (check it is upright)")
        if navdata is not None and navdata.state & DroneState.LOW_BATTERY:
            battery = navdata.demo.battery_pct if navdata.demo else "?"
            raise RuntimeError(f"battery at {battery}%: too low to take off; charge or swap it")
        with self._lock:
            self._climb_to = self.config.flight_height_m
            self._climb_deadline = time.monotonic() + 2 * self.config.flight_timeout_s
            self._link_lost = False
        client.commands.set_fly(True)
        if wait and client.navdata.wait_for(lambda n: n.control_state in AIRBORNE,
                                            self.config.flight_timeout_s) is None:
            client.commands.set_fly(False)
            raise RuntimeError(f"the drone did not take off within {self.config.flight_timeout_s} s "
                               f"(it reports {_describe(client.navdata.latest)})")

    def land(self, wait: bool = True) -> None:
        """Land; with ``wait``, until the drone reports it has (a warning after ``flight_timeout_s``)."""
        client = self._require_client()
        with self._lock:
            self._climb_to = None
        client.commands.set_fly(False)
        if wait and client.navdata.wait_for(
                lambda n: not n.state & DroneState.FLYING, self.config.flight_timeout_s) is None:
            logger.warning("the drone did not report landing within %s s (it reports %s)",
                           self.config.flight_timeout_s, _describe(client.navdata.latest))

    def emergency(self) -> None:
        """Cut the motors now (AT*REF emergency): the drone falls. ``take_off()`` clears it."""
        client = self._require_client()
        client.commands.set_fly(False)
        with self._lock:
            self._climb_to = None
        navdata = client.navdata.latest
        if navdata is None or not navdata.state & DroneState.EMERGENCY:
            self._request_emergency(True)
        logger.warning("emergency: motors cut")

    def _request_emergency(self, on: bool) -> None:
        # The emergency bit toggles the drone's state: hold it until the state is the one wanted.
        with self._lock:
            self._emergency_target = on
            self._emergency_deadline = time.monotonic() + 2.0

    # -- the loop ----------------------------------------------------------------------------------

    @check_if_not_connected
    def get_observation(self) -> RobotObservation:
        """The newest frame and navdata, without waiting. Accelerations are the strongest reading since
        the previous observation, so an impact between two frames is not lost (as in the simulator)."""
        client = self._client
        navdata = client.navdata.latest
        with self._lock:
            acc = self._acc_peak or self._acc_last
            self._acc_peak = None
        obs: dict = dict.fromkeys(STATE_KEYS, 0.0)
        if navdata is not None and navdata.demo is not None:
            d = navdata.demo
            vx, vy, vz = frames.vector_to_rep103(d.vx_mm_s / 1000.0, d.vy_mm_s / 1000.0, d.vz_mm_s / 1000.0)
            roll, pitch, yaw = frames.angles_to_rep103(d.theta_mdeg, d.phi_mdeg, d.psi_mdeg)
            obs.update({"x.vel": vx, "y.vel": vy, "z.vel": vz, "roll.pos": roll, "pitch.pos": pitch,
                        "yaw.pos": yaw, "z.pos": d.altitude_mm / 1000.0, "battery.pct": float(d.battery_pct)})
        obs["x.acc"], obs["y.acc"], obs["z.acc"] = acc
        obs[self.config.camera] = client.video.latest_image
        age = client.video.age_s
        if age > STALE_VIDEO_S and time.monotonic() - self._stale_warned > STALE_VIDEO_S:
            self._stale_warned = time.monotonic()
            logger.warning("the newest video frame is %.1f s old: the video link is reconnecting", age)
        return obs

    @check_if_not_connected
    def send_action(self, action: RobotAction) -> RobotAction:
        """Clip to [-1, 1] and fly it (the command thread repeats it every 30 ms); act on flight keys.
        Returns the velocities sent."""
        missing = [k for k in ACTION_KEYS if k not in action]
        unknown = [k for k in action if k not in ACTION_KEYS and k not in FLIGHT_COMMANDS]
        if missing or unknown:
            raise ValueError(f"an ARDrone action has the keys {', '.join(ACTION_KEYS)} (and optionally "
                             f"{', '.join(FLIGHT_COMMANDS)}); missing {missing}, unknown {unknown}")
        if action.get(EMERGENCY):
            self.emergency()
        elif action.get(LAND):
            self.land(wait=False)
        elif action.get(TAKEOFF):
            try:
                self.take_off(wait=False)
            except RuntimeError as exc:
                logger.error("%s", exc)
        values = tuple(float(np.clip(float(action[k]), -1.0, 1.0)) for k in ACTION_KEYS)
        with self._lock:
            self._action = values
            self._action_time = time.monotonic()
        return dict(zip(ACTION_KEYS, values, strict=True))

    def _on_navdata(self, navdata: Navdata) -> None:
        if navdata.phys is None:
            return
        mg = frames.vector_to_rep103(*navdata.phys.accelerometers_mg)
        acc = tuple(a * frames.STANDARD_GRAVITY / 1000.0 for a in mg)
        with self._lock:
            self._acc_last = acc
            if self._acc_peak is None or _jolt(acc) > _jolt(self._acc_peak):
                self._acc_peak = acc

    def _guard(self) -> None:
        """Runs in the command thread before every datagram: the safety rules, then the motion."""
        client = self._client
        if client is None:
            return
        c = self.config
        now = time.monotonic()
        navdata = client.navdata.latest
        if not threading.main_thread().is_alive():
            client.commands.set_fly(False)
        if navdata is not None and client.navdata.age_s > c.link_timeout_s:
            if not self._link_lost:
                self._link_lost = True
                logger.error("no navdata for %.1f s: %s", client.navdata.age_s,
                             "landing" if c.on_link_loss == "land" else "hovering until it is back")
            if c.on_link_loss == "land":
                client.commands.set_fly(False)
                with self._lock:
                    self._climb_to = None
            client.commands.set_motion(None)
            return
        if self._link_lost:
            self._link_lost = False
            logger.warning("navdata is back")
        with self._lock:
            action, action_time = self._action, self._action_time
            climb_to, climb_deadline = self._climb_to, self._climb_deadline
            target, deadline = self._emergency_target, self._emergency_deadline
        if target is not None:
            reached = navdata is not None and bool(navdata.state & DroneState.EMERGENCY) == target
            if reached or now > deadline:
                client.commands.set_emergency_bit(False)
                with self._lock:
                    self._emergency_target = None
            else:
                client.commands.set_emergency_bit(True)
        fresh = now - action_time <= c.action_timeout_s
        motion = frames.pcmd_from_action(*action) if fresh else None
        if climb_to is not None and navdata is not None and navdata.demo is not None \
                and navdata.control_state in AIRBORNE:
            error = climb_to - navdata.demo.altitude_mm / 1000.0
            if abs(error) < HEIGHT_TOLERANCE_M or now > climb_deadline:
                with self._lock:
                    self._climb_to = None
            else:
                roll, pitch, _, yaw = motion or (0.0, 0.0, 0.0, 0.0)
                motion = (roll, pitch, float(np.clip(HEIGHT_GAIN * error, -1.0, 1.0)), yaw)
        if motion is not None and not any(motion):
            motion = None
        client.commands.set_motion(motion)

    @check_if_not_connected
    def disconnect(self) -> None:
        """Land (waiting up to ``flight_timeout_s``), then close the links."""
        try:
            client = self._client
            navdata = client.navdata.latest
            if client.commands.fly or (navdata is not None and navdata.state & DroneState.FLYING):
                self.land(wait=True)
        finally:
            self._close()
        logger.info("%s disconnected", self)

    def _close(self) -> None:
        if self._atexit is not None:
            atexit.unregister(self._atexit)
            self._atexit = None
        client, self._client = self._client, None
        if client is not None:
            client.close()

    def _require_client(self) -> ARDroneClient:
        if self._client is None:
            raise DeviceNotConnectedError(f"{self} is not connected. Run `.connect()` first.")
        return self._client


def _jolt(acc: tuple[float, float, float]) -> float:
    """How far a specific-force reading is from resting level (m/s^2)."""
    return math.dist(acc, (0.0, 0.0, frames.STANDARD_GRAVITY))


def _same_setting(reported: str | None, asked: str) -> bool:
    if reported is None:
        return False
    if reported.upper() == asked.upper():
        return True
    try:
        return math.isclose(float(reported), float(asked), rel_tol=1e-4, abs_tol=1e-6)
    except ValueError:
        return False


def _describe(navdata: Navdata | None) -> str:
    if navdata is None:
        return "no navdata"
    try:
        state = ControlState(navdata.control_state).name
    except ValueError:
        state = str(navdata.control_state)
    return f"control state {state}, state bits {navdata.state!r}"
