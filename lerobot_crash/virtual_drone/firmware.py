"""The virtual AR.Drone's firmware: what the drone does with AT commands, and the navdata it reports,
over a simulated drone. No sockets here (``server.py`` carries the bytes).

It refuses what the real drone refuses: a command whose sequence number is not above the last one
executed (1 restarts the count, as does the 2 s watchdog), AT*PCMD while not flying, AT*CONFIG
without the AT*CONFIG_IDS of the current session once a session is set, take-off in emergency or
on a low battery. Emergency toggles on the rising edge of the REF emergency bit, as clients that
hold the bit until the state changes (node-ar-drone) and those that send it once (ardrone_autonomy)
both expect.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

from lerobot_crash.envs.sim import DroneState as SimState
from lerobot_crash.envs.sim import Simulator
from lerobot_crash.robots.ardrone.protocol import at_commands as at
from lerobot_crash.robots.ardrone.protocol import frames
from lerobot_crash.robots.ardrone.protocol.navdata import (
    ControlState,
    Demo,
    DroneState,
    OptionTag,
    PhysMeasures,
    encode_navdata,
    option_mask,
)

WATCHDOG_S = 2.0
NAVDATA_DEMO_PERIOD_S = 1 / 15
NAVDATA_FULL_PERIOD_S = 1 / 200
LOW_BATTERY_PCT = 20.0
DEFAULT_ID = "00000000"
ID_KEYS = {"custom:session_id": 0, "custom:profile_id": 1, "custom:application_id": 2}
# Control states in which the drone obeys AT*PCMD.
_MOVING = (ControlState.FLYING, ControlState.HOVERING)
# Bits the firmware always shows: its threads are running, the camera is ready.
_ALWAYS = (DroneState.VIDEO_ENABLED | DroneState.CAMERA_READY | DroneState.ALTITUDE_CONTROL
           | DroneState.PIC_VERSION_OK | DroneState.ATCODEC_THREAD_ON | DroneState.NAVDATA_THREAD_ON
           | DroneState.VIDEO_THREAD_ON | DroneState.ACQUISITION_THREAD_ON)


def default_configuration(sim: Simulator) -> dict[str, str]:
    """The keys this firmware knows, at their values for the simulated drone."""
    d = sim.drone
    return {
        "general:num_version_soft": "2.4.8",
        "general:ardrone_name": "virtual_ardrone",
        "general:navdata_demo": "FALSE",
        "general:navdata_options": str(option_mask(OptionTag.DEMO)),
        "control:outdoor": "FALSE",
        "control:flight_without_shell": "FALSE",
        "control:euler_angle_max": f"{d.max_tilt_rad:.6f}",
        "control:control_vz_max": str(round(d.max_vertical_speed * 1000)),
        "control:control_yaw": f"{d.max_yaw_rate:.6f}",
        "control:altitude_max": "3000",
        "video:video_codec": "129",
        "video:video_channel": "0",
        "video:codec_fps": "30",
        "custom:session_id": DEFAULT_ID,
        "custom:profile_id": DEFAULT_ID,
        "custom:application_id": DEFAULT_ID,
    }


class Firmware:
    def __init__(self, sim: Simulator, start_pose: int = 0):
        self.sim = sim
        self.start_pose = start_pose
        self.configuration = default_configuration(sim)
        self.counters: Counter[str] = Counter()
        self.control_state = ControlState.LANDED
        self.bootstrap = True
        self.ack = False
        self.emergency = False
        self.com_watchdog = False
        self.config_dump_requested = False
        self.last_sequence = 0
        self.last_command_time: float | None = None
        self._emergency_bit = False
        self._pending_ids: tuple[str, ...] | None = None
        self._pcmd: tuple[float, float, float, float] | None = None  # None: hover
        self._navdata_sequence = 0

    # -- AT commands -------------------------------------------------------------------------------

    def receive(self, datagram: bytes, now: float) -> None:
        commands, malformed = at.parse_datagram(datagram)
        self.counters["malformed"] += malformed
        for command in commands:
            if command.sequence == 1:
                self.last_sequence = 0
            if command.sequence <= self.last_sequence:
                self.counters["stale_sequence"] += 1
                continue
            self.last_sequence = command.sequence
            self.last_command_time = now
            pending_ids, self._pending_ids = self._pending_ids, None
            try:
                self._execute(command, pending_ids)
            except (ValueError, IndexError):
                self.counters["malformed"] += 1

    def _execute(self, command: at.ReceivedCommand, pending_ids: tuple[str, ...] | None) -> None:
        name = command.name
        if name == "REF":
            self._ref(command.int_arg(0))
        elif name == "PCMD":
            self._pcmd_command(command)
        elif name == "CONFIG_IDS":
            self._pending_ids = tuple(command.args[:3])
        elif name == "CONFIG":
            self._config(command.args[0], command.args[1], pending_ids)
        elif name == "CTRL":
            mode = command.int_arg(0)
            if mode == at.CTRL_ACK:
                self.ack = False
            elif mode == at.CTRL_GET_CONFIG:
                self.config_dump_requested = True
        elif name == "COMWDG":
            self.com_watchdog = False
        elif name == "FTRIM":
            self.counters["ftrim" if not self.sim.flying else "ftrim_in_flight_ignored"] += 1
        elif name == "CALIB":
            self.counters["calib" if self.sim.flying else "calib_landed_ignored"] += 1
        else:
            self.counters["unknown_command"] += 1

    def _ref(self, bits: int) -> None:
        emergency_bit = bool(bits & at.REF_EMERGENCY)
        if emergency_bit and not self._emergency_bit:
            self._toggle_emergency()
        self._emergency_bit = emergency_bit
        if self.emergency:
            return
        if bits & at.REF_TAKEOFF:
            if self.control_state == ControlState.LANDED:
                if self.sim.state().battery_pct < LOW_BATTERY_PCT:
                    self.counters["takeoff_refused_battery"] += 1
                    return
                self.sim.take_off()
                self.control_state = ControlState.TAKING_OFF
        elif self.control_state in (ControlState.TAKING_OFF, *_MOVING):
            self.sim.land()
            self.control_state = ControlState.LANDING
            self._pcmd = None

    def _toggle_emergency(self) -> None:
        if not self.emergency:
            self.emergency = True
            self.sim.emergency()
            self.control_state = ControlState.LANDED
            self._pcmd = None
        elif not self.sim.flying:
            self.emergency = False
            if self.sim.cannot_recover:
                # Someone picks the drone up and carries it back to where it started.
                self.sim.reset(self.start_pose, airborne=False)
                self.counters["carried_back"] += 1

    def _pcmd_command(self, command: at.ReceivedCommand) -> None:
        progressive = command.int_arg(0) & at.PCMD_PROGRESSIVE
        if self.control_state not in _MOVING:
            if progressive:
                self.counters["pcmd_not_flying"] += 1
            return
        if not progressive:
            self._pcmd = None
            return
        values = tuple(float(np.clip(command.float_arg(i), -1.0, 1.0)) for i in range(1, 5))
        if not all(math.isfinite(v) for v in values):
            raise ValueError("non-finite PCMD")
        self._pcmd = values

    def _config(self, key: str, value: str, ids: tuple[str, ...] | None) -> None:
        session = (self.configuration["custom:session_id"], self.configuration["custom:profile_id"],
                   self.configuration["custom:application_id"])
        if key in ID_KEYS:
            allowed = ids is not None
        elif ids is None:
            allowed = session == (DEFAULT_ID,) * 3
        else:
            allowed = ids == session
        if not allowed or key not in self.configuration:
            self.counters["config_refused"] += 1
            return
        self.configuration[key] = value
        self.ack = True
        if key == "general:navdata_demo":
            self.bootstrap = False
        limits = {"control:euler_angle_max": ("max_tilt_rad", 1.0),
                  "control:control_vz_max": ("max_vertical_speed", 1e-3),
                  "control:control_yaw": ("max_yaw_rate", 1.0)}
        if key in limits:
            field, scale = limits[key]
            self.sim.set_flight_limits(**{field: float(value) * scale})

    # -- time --------------------------------------------------------------------------------------

    def update(self, now: float, state: SimState) -> None:
        """Watchdog and the take-off / landing / emergency transitions, from the simulated drone."""
        if self.last_command_time is not None and now - self.last_command_time > WATCHDOG_S:
            if not self.com_watchdog:
                self.counters["watchdog"] += 1
            self.com_watchdog = True
            self.last_sequence = 0
            self._pcmd = None
        if not state.flying:
            if self.control_state in _MOVING or (self.control_state == ControlState.TAKING_OFF
                                                 and self.sim.cannot_recover):
                self.emergency = True  # the motors stopped in flight: flipped, or cannot take off
            self.control_state = ControlState.LANDED
            self._pcmd = None
        elif self.control_state == ControlState.TAKING_OFF and \
                state.altitude_m > 0.85 * self.sim.drone.flying_height_m:
            self.control_state = ControlState.HOVERING
        elif self.control_state in _MOVING:
            self.control_state = ControlState.HOVERING if self._pcmd is None else ControlState.FLYING
            if state.battery_pct <= 0.0:
                self.sim.land()
                self.control_state = ControlState.LANDING

    def action(self) -> np.ndarray:
        """The simulator's action (DESIGN.md's four fractions) for what the drone was told."""
        if self._pcmd is None or self.com_watchdog or self.control_state not in _MOVING:
            return np.zeros(4)
        return np.array(frames.action_from_pcmd(*self._pcmd))

    # -- navdata -----------------------------------------------------------------------------------

    @property
    def navdata_demo(self) -> bool:
        return self.configuration["general:navdata_demo"] == "TRUE"

    @property
    def navdata_period_s(self) -> float:
        return NAVDATA_DEMO_PERIOD_S if self.bootstrap or self.navdata_demo else NAVDATA_FULL_PERIOD_S

    def state_bits(self, state: SimState) -> DroneState:
        bits = _ALWAYS
        for flag, on in ((DroneState.FLYING, state.flying), (DroneState.NAVDATA_DEMO, self.navdata_demo),
                         (DroneState.NAVDATA_BOOTSTRAP, self.bootstrap), (DroneState.COMMAND_ACK, self.ack),
                         (DroneState.COM_WATCHDOG, self.com_watchdog), (DroneState.EMERGENCY, self.emergency),
                         (DroneState.LOW_BATTERY, state.battery_pct < LOW_BATTERY_PCT),
                         (DroneState.ANGLES_OUT_OF_RANGE, self.sim.cannot_recover)):
            if on:
                bits |= flag
        return bits

    def navdata_packet(self, state: SimState, accelerometer: np.ndarray, uptime_s: float) -> bytes:
        """The next navdata packet; ``accelerometer`` (m/s^2, body, REP-103) is the strongest reading
        since the previous packet, so a short impact shows in one of them."""
        self._navdata_sequence += 1
        bits = self.state_bits(state)
        if self.bootstrap:
            return encode_navdata(bits, self._navdata_sequence)
        theta, phi, psi = frames.angles_from_rep103(state.roll, state.pitch, state.yaw_estimate)
        vx, vy, vz = frames.vector_from_rep103(*(1000.0 * state.velocity_estimate))
        demo = Demo(control_state=int(self.control_state), fly_state=0, battery_pct=int(state.battery_pct),
                    theta_mdeg=theta, phi_mdeg=phi, psi_mdeg=psi, altitude_mm=round(1000 * state.altitude_m),
                    vx_mm_s=vx, vy_mm_s=vy, vz_mm_s=vz)
        accs = frames.vector_from_rep103(*(accelerometer * 1000.0 / frames.STANDARD_GRAVITY))
        gyros = frames.vector_from_rep103(*np.degrees(state.gyro))
        phys = PhysMeasures(accelerometers_mg=accs, gyros_deg_s=gyros, accs_temp=40.0)
        mask = int(self.configuration["general:navdata_options"]) if self.navdata_demo else ~0
        return encode_navdata(
            bits, self._navdata_sequence, demo=demo if mask & option_mask(OptionTag.DEMO) else None,
            time_s=uptime_s if mask & option_mask(OptionTag.TIME) else None,
            phys=phys if mask & option_mask(OptionTag.PHYS_MEASURES) else None)

    def configuration_dump(self) -> bytes:
        return "".join(f"{k} = {v}\n" for k, v in self.configuration.items()).encode("ascii")
