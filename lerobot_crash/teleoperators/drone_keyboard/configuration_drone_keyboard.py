from __future__ import annotations

from dataclasses import dataclass

from lerobot.teleoperators.config import TeleoperatorConfig

from lerobot_crash.teleoperators.drone_keyboard.key_sources import parse_key_script

KEY_SOURCES = ("auto", "pynput", "terminal", "script")


@TeleoperatorConfig.register_subclass("drone_keyboard")
@dataclass
class DroneKeyboardTeleopConfig(TeleoperatorConfig):
    """Fly a drone from the keyboard: w/s forward/back, a/d left/right, i/k up/down, j/l turn
    left/right, t take off, h land, space emergency (motors off), c take or hand back control."""

    # Command (fraction of the drone's maximum) while a key is held: horizontal, vertical, yaw.
    speed: float = 0.5
    vertical_speed: float = 0.5
    yaw_speed: float = 0.5
    # Where keys come from: "auto" (pynput when there is a display, else this terminal), "pynput",
    # "terminal", or "script" (the timed key presses of key_script).
    key_source: str = "auto"
    # For key_source=script: "START[-END]:KEY, ..." in seconds into the control loop, e.g.
    # "0.5:t,2-4:w,5:h" (take off, forward for 2 s, land).
    key_script: str | None = None
    # Read the keys from this terminal device (e.g. /dev/pts/3, see `tty`) instead of stdin.
    tty: str | None = None
    # A terminal sends no key release: a key counts as held this long (s) after its last press or
    # auto-repeat (longer than a terminal's usual 0.5 s repeat delay).
    terminal_hold_s: float = 0.7
    # Whether the pilot flies from the start; False leaves the drone to an autopilot until a flight
    # key (or c) is pressed (see DroneKeyboardTeleop.in_control).
    start_in_control: bool = True

    def __post_init__(self):
        if self.key_source not in KEY_SOURCES:
            raise ValueError(f"--teleop.key_source={self.key_source!r}: choose one of {', '.join(KEY_SOURCES)}")
        for name in ("speed", "vertical_speed", "yaw_speed"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(f"--teleop.{name}={getattr(self, name)}: a fraction in (0, 1]")
        if self.key_script is not None:
            parse_key_script(self.key_script)  # a typo fails here, not mid-flight
        if self.terminal_hold_s <= 0:
            raise ValueError(f"--teleop.terminal_hold_s={self.terminal_hold_s}: must be positive")
