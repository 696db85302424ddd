"""Navdata: the packets an AR.Drone 2.0 sends on UDP 5554 (ARDroneLib ``navdata_common.h``, ``config.h``).

A packet is little-endian: u32 header 0x55667788, u32 drone state bits, u32 sequence number, u32
vision flag, then options, each u16 tag + u16 size (the size counts the 4-byte option header), the
last being the checksum option (tag 0xFFFF: u32 sum of every byte before it). The drone starts in
bootstrap mode (no options) after a client sends ``01 00 00 00`` to port 5554; it sends the demo
option at about 15 Hz once ``general:navdata_demo`` is TRUE, every option at about 200 Hz otherwise.

Units are the drone's: angles in millidegrees, altitude in mm, velocities in mm/s, accelerations in mg,
rotation rates in deg/s, in the drone's frame (x forward, y right, z down; yaw clockwise). Converting
to REP-103 is the robot's job.
"""

from __future__ import annotations

import enum
import struct
from collections import Counter
from dataclasses import dataclass

NAVDATA_HEADER = 0x55667788
# What a client sends to port 5554 to be sent navdata.
NAVDATA_WAKE = b"\x01\x00\x00\x00"

_HEADER = struct.Struct("<IIII")
_OPTION = struct.Struct("<HH")
_CHECKSUM = struct.Struct("<HHI")


class DroneState(enum.IntFlag):
    """The 32 state bits of every navdata packet (``ARDRONE_*_MASK`` in ``config.h``)."""

    FLYING = 1 << 0
    VIDEO_ENABLED = 1 << 1
    VISION_ENABLED = 1 << 2
    ANGULAR_SPEED_CONTROL = 1 << 3
    ALTITUDE_CONTROL = 1 << 4
    USER_FEEDBACK_START = 1 << 5
    COMMAND_ACK = 1 << 6  # a configuration command was received; cleared by AT*CTRL=ACK
    CAMERA_READY = 1 << 7
    TRAVELLING = 1 << 8
    USB_READY = 1 << 9
    NAVDATA_DEMO = 1 << 10
    NAVDATA_BOOTSTRAP = 1 << 11
    MOTORS_PROBLEM = 1 << 12
    COM_LOST = 1 << 13
    SOFTWARE_FAULT = 1 << 14
    LOW_BATTERY = 1 << 15
    USER_EMERGENCY_LANDING = 1 << 16
    TIMER_ELAPSED = 1 << 17
    MAGNETO_NEEDS_CALIBRATION = 1 << 18
    ANGLES_OUT_OF_RANGE = 1 << 19
    TOO_MUCH_WIND = 1 << 20
    ULTRASOUND_DEAF = 1 << 21
    CUTOUT = 1 << 22
    PIC_VERSION_OK = 1 << 23
    ATCODEC_THREAD_ON = 1 << 24
    NAVDATA_THREAD_ON = 1 << 25
    VIDEO_THREAD_ON = 1 << 26
    ACQUISITION_THREAD_ON = 1 << 27
    CTRL_WATCHDOG = 1 << 28
    ADC_WATCHDOG = 1 << 29
    COM_WATCHDOG = 1 << 30  # no command for 2 s: the drone hovers until AT*COMWDG
    EMERGENCY = 1 << 31


class ControlState(enum.IntEnum):
    """The major control state: the upper 16 bits of the demo option's ``ctrl_state``."""

    DEFAULT = 0
    INIT = 1
    LANDED = 2
    FLYING = 3
    HOVERING = 4
    TEST = 5
    TAKING_OFF = 6
    GOTO_FIX = 7
    LANDING = 8
    LOOPING = 9


class OptionTag(enum.IntEnum):
    """Option tags of navdata (``navdata_keys.h``); a tag outside this list marks a corrupt packet."""

    DEMO = 0
    TIME = 1
    RAW_MEASURES = 2
    PHYS_MEASURES = 3
    GYROS_OFFSETS = 4
    EULER_ANGLES = 5
    REFERENCES = 6
    TRIMS = 7
    RC_REFERENCES = 8
    PWM = 9
    ALTITUDE = 10
    VISION_RAW = 11
    VISION_OF = 12
    VISION = 13
    VISION_PERF = 14
    TRACKERS_SEND = 15
    VISION_DETECT = 16
    WATCHDOG = 17
    ADC_DATA_FRAME = 18
    VIDEO_STREAM = 19
    GAMES = 20
    PRESSURE_RAW = 21
    MAGNETO = 22
    WIND_SPEED = 23
    KALMAN_PRESSURE = 24
    HDVIDEO_STREAM = 25
    WIFI = 26
    ZIMMU_3000 = 27
    CHECKSUM = 0xFFFF


def option_mask(*tags: OptionTag) -> int:
    """The ``general:navdata_options`` bit mask that asks for these options in demo mode."""
    mask = 0
    for tag in tags:
        mask |= 1 << int(tag)
    return mask


# navdata_demo_t after its option header: ctrl_state, vbat_flying_percentage, theta, phi, psi,
# altitude, vx, vy, vz, num_frames; then 36 + 12 + 4 + 4 + 36 + 12 bytes of deprecated camera fields.
_DEMO = struct.Struct("<IIfffifffI")
DEMO_SIZE = 148
# navdata_phys_measures_t (packed): accs_temp, gyro_temp, phys_accs[3], phys_gyros[3], alim3V3,
# vrefEpson, vrefIDG.
_PHYS = struct.Struct("<fH3f3fIII")
PHYS_MEASURES_SIZE = 4 + _PHYS.size  # 46
_TIME = struct.Struct("<I")
TIME_SIZE = 4 + _TIME.size


@dataclass(frozen=True)
class Demo:
    control_state: int  # ControlState, kept as int so an unknown value from a newer firmware is not lost
    fly_state: int  # the lower 16 bits of ctrl_state
    battery_pct: int
    theta_mdeg: float  # pitch, nose up positive
    phi_mdeg: float  # roll, right wing down positive
    psi_mdeg: float  # yaw, clockwise positive
    altitude_mm: int
    vx_mm_s: float  # forward
    vy_mm_s: float  # right
    vz_mm_s: float  # down
    frame_index: int = 0


@dataclass(frozen=True)
class PhysMeasures:
    accelerometers_mg: tuple[float, float, float]  # specific force, drone frame: about (0, 0, -1000) at rest
    gyros_deg_s: tuple[float, float, float]
    accs_temp: float = 0.0
    gyro_temp: int = 0
    alim3v3: int = 0
    vref_epson: int = 0
    vref_idg: int = 0


@dataclass(frozen=True)
class Navdata:
    state: DroneState
    sequence: int
    vision_flag: int
    demo: Demo | None = None
    time_s: float | None = None  # drone time since boot
    phys: PhysMeasures | None = None

    @property
    def control_state(self) -> int | None:
        return None if self.demo is None else self.demo.control_state


class NavdataError(ValueError):
    """Why a packet was dropped: ``reason`` is one of the counters of ``NavdataReceiver``."""

    def __init__(self, reason: str, detail: str):
        super().__init__(f"{reason}: {detail}")
        self.reason = reason


def checksum(data: bytes) -> int:
    return sum(data) & 0xFFFFFFFF


def encode_time(time_s: float) -> int:
    """The drone's clock: 11 bits of seconds above 21 bits of microseconds."""
    seconds = int(time_s)
    micros = int(round((time_s - seconds) * 1e6)) % (1 << 21)
    return ((seconds & 0x7FF) << 21) | micros


def decode_time(raw: int) -> float:
    return (raw >> 21) + (raw & 0x1FFFFF) / 1e6


def encode_navdata(state: int, sequence: int, vision_flag: int = 0, demo: Demo | None = None,
                   time_s: float | None = None, phys: PhysMeasures | None = None) -> bytes:
    """A packet as the drone builds it: options in tag order, then the checksum."""
    out = bytearray(_HEADER.pack(NAVDATA_HEADER, int(state) & 0xFFFFFFFF, sequence, vision_flag))
    if demo is not None:
        body = _DEMO.pack((demo.control_state << 16) | (demo.fly_state & 0xFFFF), demo.battery_pct,
                          demo.theta_mdeg, demo.phi_mdeg, demo.psi_mdeg, demo.altitude_mm,
                          demo.vx_mm_s, demo.vy_mm_s, demo.vz_mm_s, demo.frame_index)
        body += bytes(DEMO_SIZE - 4 - len(body))
        out += _OPTION.pack(OptionTag.DEMO, DEMO_SIZE) + body
    if time_s is not None:
        out += _OPTION.pack(OptionTag.TIME, TIME_SIZE) + _TIME.pack(encode_time(time_s))
    if phys is not None:
        out += _OPTION.pack(OptionTag.PHYS_MEASURES, PHYS_MEASURES_SIZE) + _PHYS.pack(
            phys.accs_temp, phys.gyro_temp, *phys.accelerometers_mg, *phys.gyros_deg_s,
            phys.alim3v3, phys.vref_epson, phys.vref_idg)
    out += _CHECKSUM.pack(OptionTag.CHECKSUM, _CHECKSUM.size, checksum(out))
    return bytes(out)


_KNOWN_TAGS = frozenset(int(t) for t in OptionTag)


def parse_navdata(packet: bytes) -> Navdata:
    """Parse one packet; raises ``NavdataError`` for anything the SDK would drop."""
    if len(packet) < _HEADER.size + _CHECKSUM.size:
        raise NavdataError("short", f"{len(packet)} bytes")
    header, state, sequence, vision = _HEADER.unpack_from(packet)
    if header != NAVDATA_HEADER:
        raise NavdataError("bad_header", f"0x{header:08x}")
    demo = time_s = phys = None
    offset = _HEADER.size
    while True:
        if offset + _OPTION.size > len(packet):
            raise NavdataError("short", f"option header at byte {offset} of {len(packet)}")
        tag, size = _OPTION.unpack_from(packet, offset)
        if tag not in _KNOWN_TAGS:
            raise NavdataError("unknown_option", f"tag {tag} at byte {offset}")
        if size < _OPTION.size or offset + size > len(packet):
            raise NavdataError("short", f"option {tag} of {size} bytes at byte {offset} of {len(packet)}")
        body = packet[offset + _OPTION.size:offset + size]
        if tag == OptionTag.CHECKSUM:
            if size != _CHECKSUM.size:
                raise NavdataError("short", f"checksum option of {size} bytes")
            (sent,) = struct.unpack_from("<I", body)
            if sent != checksum(packet[:offset]):
                raise NavdataError("bad_checksum", f"sent {sent}, computed {checksum(packet[:offset])}")
            break
        if tag == OptionTag.DEMO:
            if len(body) < _DEMO.size:
                raise NavdataError("short", f"demo option of {size} bytes")
            ctrl, battery, theta, phi, psi, altitude, vx, vy, vz, frames = _DEMO.unpack_from(body)
            demo = Demo(control_state=ctrl >> 16, fly_state=ctrl & 0xFFFF, battery_pct=battery,
                        theta_mdeg=theta, phi_mdeg=phi, psi_mdeg=psi, altitude_mm=altitude,
                        vx_mm_s=vx, vy_mm_s=vy, vz_mm_s=vz, frame_index=frames)
        elif tag == OptionTag.TIME:
            if len(body) < _TIME.size:
                raise NavdataError("short", f"time option of {size} bytes")
            time_s = decode_time(_TIME.unpack_from(body)[0])
        elif tag == OptionTag.PHYS_MEASURES:
            if len(body) < _PHYS.size:
                raise NavdataError("short", f"phys_measures option of {size} bytes")
            v = _PHYS.unpack_from(body)
            phys = PhysMeasures(accs_temp=v[0], gyro_temp=v[1], accelerometers_mg=tuple(v[2:5]),
                                gyros_deg_s=tuple(v[5:8]), alim3v3=v[8], vref_epson=v[9], vref_idg=v[10])
        offset += size
    return Navdata(state=DroneState(state), sequence=sequence, vision_flag=vision, demo=demo,
                   time_s=time_s, phys=phys)


class NavdataReceiver:
    """Turns datagrams into ``Navdata``, dropping and counting what the SDK drops, never raising.

    A packet whose sequence number is not above the previous packet's is dropped ("stale"), but, as
    in ARDroneLib, becomes the new reference, so a drone that restarted its count loses one packet,
    not the link. A packet with the com-watchdog bit restarts the count too."""

    def __init__(self) -> None:
        self.dropped: Counter[str] = Counter()
        self.received = 0
        self._last_sequence: int | None = None

    def reset_sequence(self) -> None:
        self._last_sequence = None

    def feed(self, packet: bytes) -> Navdata | None:
        try:
            navdata = parse_navdata(packet)
        except NavdataError as exc:
            self.dropped[exc.reason] += 1
            return None
        previous = self._last_sequence
        self._last_sequence = navdata.sequence
        if navdata.state & DroneState.COM_WATCHDOG:
            previous = None
        if previous is not None and navdata.sequence <= previous:
            self.dropped["stale"] += 1
            return None
        self.received += 1
        return navdata
