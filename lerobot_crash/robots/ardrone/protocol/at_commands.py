"""AT commands: the text an AR.Drone 2.0 reads on UDP 5556 (ARDroneLib ``at_msgs.h``, Developer Guide ch. 6).

A command is ``AT*NAME=<sequence>[,<arg>...]\\r``. Several commands may share one datagram, which must
not exceed 1024 bytes (the drone rejects the whole datagram otherwise). Floats travel as the signed
int32 that has the same IEEE-754 bits (-0.8 is sent as -1085485875). The drone ignores a command whose
sequence number is lower than the last one it executed; sequence number 1 restarts the count.

This module encodes commands for the client and parses them for the virtual drone; it knows nothing
of sockets or LeRobot.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

# AT*REF: bits 18, 20, 22, 24 and 28 are always set; bit 9 asks to fly, bit 8 toggles emergency.
REF_BASE = (1 << 18) | (1 << 20) | (1 << 22) | (1 << 24) | (1 << 28)  # 0x11540000 = 290717696
REF_TAKEOFF = 1 << 9
REF_EMERGENCY = 1 << 8

# AT*PCMD flag bit 0: use the four arguments ("progressive"); 0 means hover on the drone's own estimate.
PCMD_PROGRESSIVE = 1 << 0

# AT*CTRL modes (ARDroneLib ``ardrone_api.h``).
CTRL_GET_CONFIG = 4  # CFG_GET_CONTROL_MODE: the drone writes its configuration to TCP 5559
CTRL_ACK = 5  # ACK_CONTROL_MODE: clears the configuration-ACK bit of the navdata state

# AT*CALIB device numbers.
CALIB_MAGNETOMETER = 0

MAX_DATAGRAM_BYTES = 1024


class ATCommandError(ValueError):
    """A command that the drone would reject (too long, malformed)."""


def float_to_int32(value: float) -> int:
    """The int32 whose bits are the IEEE-754 single-precision ``value``: how AT commands carry floats."""
    return struct.unpack("<i", struct.pack("<f", value))[0]


def int32_to_float(value: int) -> float:
    return struct.unpack("<f", struct.pack("<i", value))[0]


def _quote(text: str) -> str:
    if '"' in text or "\r" in text or "\n" in text:
        raise ATCommandError(f"AT*CONFIG strings cannot contain quotes or line breaks: {text!r}")
    return f'"{text}"'


@dataclass(frozen=True)
class ATCommand:
    """One command without its sequence number (assigned when it is sent)."""

    name: str  # REF, PCMD, FTRIM, CONFIG, CONFIG_IDS, CTRL, COMWDG, CALIB
    args: tuple[str, ...] = ()

    def encode(self, sequence: int) -> bytes:
        tail = "".join("," + a for a in self.args)
        return f"AT*{self.name}={sequence}{tail}\r".encode("ascii")


def ref(takeoff: bool = False, emergency: bool = False) -> ATCommand:
    """Take off (``takeoff``) or land (not ``takeoff``), optionally toggling emergency."""
    bits = REF_BASE | (REF_TAKEOFF if takeoff else 0) | (REF_EMERGENCY if emergency else 0)
    return ATCommand("REF", (str(bits),))


def pcmd(roll: float, pitch: float, gaz: float, yaw: float) -> ATCommand:
    """Move: each argument a fraction in [-1, 1] of the configured maximum, in the drone's own signs:
    roll > 0 tilts right, pitch < 0 tilts nose down (forward), gaz > 0 climbs, yaw > 0 turns clockwise.
    All zero sends the hover flag instead, so the drone holds position on its own estimate."""
    values = (roll, pitch, gaz, yaw)
    if not all(-1.0 <= v <= 1.0 for v in values):
        raise ATCommandError(f"AT*PCMD arguments must lie in [-1, 1], got {values}")
    if all(v == 0.0 for v in values):
        return hover()
    return ATCommand("PCMD", (str(PCMD_PROGRESSIVE), *(str(float_to_int32(v)) for v in values)))


def hover() -> ATCommand:
    return ATCommand("PCMD", ("0", "0", "0", "0", "0"))


def ftrim() -> ATCommand:
    """Flat trim: the drone takes its current attitude as level (only on the ground, on a flat floor)."""
    return ATCommand("FTRIM")


def config(key: str, value: str) -> ATCommand:
    return ATCommand("CONFIG", (_quote(key), _quote(value)))


def config_ids(session_id: str, profile_id: str, application_id: str) -> ATCommand:
    """Which configuration (session, user profile, application) the next AT*CONFIG writes to."""
    return ATCommand("CONFIG_IDS", (_quote(session_id), _quote(profile_id), _quote(application_id)))


def ctrl(mode: int) -> ATCommand:
    return ATCommand("CTRL", (str(mode), "0"))


def comwdg() -> ATCommand:
    """Resets the drone's communication-watchdog flag."""
    return ATCommand("COMWDG")


def calib(device: int = CALIB_MAGNETOMETER) -> ATCommand:
    """Calibrate a sensor (the magnetometer: only in flight, the drone turns on itself)."""
    return ATCommand("CALIB", (str(device),))


class CommandSequencer:
    """Numbers commands from 1 and packs them into datagrams of at most 1024 bytes, in order."""

    def __init__(self) -> None:
        self.last_sequence = 0

    def pack(self, commands: list[ATCommand]) -> list[bytes]:
        datagrams: list[bytes] = []
        current = b""
        for command in commands:
            self.last_sequence += 1
            encoded = command.encode(self.last_sequence)
            if len(encoded) > MAX_DATAGRAM_BYTES:
                raise ATCommandError(f"AT*{command.name} is {len(encoded)} bytes, over the drone's 1024")
            if len(current) + len(encoded) > MAX_DATAGRAM_BYTES:
                datagrams.append(current)
                current = b""
            current += encoded
        if current:
            datagrams.append(current)
        return datagrams


@dataclass(frozen=True)
class ReceivedCommand:
    """A command as the drone reads it: name, sequence number, raw arguments (strings unquoted)."""

    name: str
    sequence: int
    args: tuple[str, ...]

    def int_arg(self, index: int) -> int:
        return int(self.args[index])

    def float_arg(self, index: int) -> float:
        return int32_to_float(int(self.args[index]))


def _split_args(text: str) -> tuple[str, ...]:
    """Comma-separated arguments, where a quoted string may itself contain commas."""
    args: list[str] = []
    i = 0
    while i <= len(text):
        if i < len(text) and text[i] == '"':
            end = text.find('"', i + 1)
            if end < 0:
                raise ATCommandError(f"unterminated string in {text!r}")
            args.append(text[i + 1:end])
            i = end + 1
            if i < len(text) and text[i] != ",":
                raise ATCommandError(f"text after a string in {text!r}")
            i += 1
        else:
            end = text.find(",", i)
            end = len(text) if end < 0 else end
            args.append(text[i:end])
            i = end + 1
    return tuple(args)


def parse_datagram(datagram: bytes) -> tuple[list[ReceivedCommand], int]:
    """The commands in one datagram, and how many pieces of it were malformed (and skipped).

    A datagram over 1024 bytes is rejected whole, as the drone does. Commands end in ``\\r`` (the
    SDK's terminator; a line feed is accepted too, as the Developer Guide writes it). A trailing
    empty argument (``AT*FTRIM=5,``, as the SDK sends it) is dropped."""
    if len(datagram) > MAX_DATAGRAM_BYTES:
        return [], 1
    try:
        text = datagram.decode("ascii")
    except UnicodeDecodeError:
        return [], 1
    commands: list[ReceivedCommand] = []
    malformed = 0
    for piece in text.replace("\n", "\r").split("\r"):
        if not piece:
            continue
        try:
            if not piece.startswith("AT*") or "=" not in piece:
                raise ATCommandError(piece)
            name, rest = piece[3:].split("=", 1)
            args = _split_args(rest)
            if args and args[-1] == "" and len(args) > 1:
                args = args[:-1]
            sequence = int(args[0])
            if not (name.replace("_", "").isalpha() and name.isupper()):
                raise ATCommandError(piece)
            commands.append(ReceivedCommand(name=name, sequence=sequence, args=args[1:]))
        except (ATCommandError, ValueError):
            malformed += 1
    return commands, malformed
