"""The drone keyboard teleoperator (``--teleop.type=drone_keyboard``)."""

from lerobot_crash.teleoperators.drone_keyboard.configuration_drone_keyboard import DroneKeyboardTeleopConfig
from lerobot_crash.teleoperators.drone_keyboard.teleop_drone_keyboard import DroneKeyboardTeleop

__all__ = ["DroneKeyboardTeleop", "DroneKeyboardTeleopConfig"]
