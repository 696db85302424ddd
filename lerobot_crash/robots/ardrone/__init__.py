"""The Parrot AR.Drone 2.0 (``--robot.type=ardrone``), laid out as ``lerobot/robots/koch_follower``."""

from lerobot_crash.robots.ardrone.ardrone import ARDrone
from lerobot_crash.robots.ardrone.config_ardrone import ARDroneConfig

__all__ = ["ARDrone", "ARDroneConfig"]
