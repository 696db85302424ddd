"""The Parrot AR.Drone 2.0 (``--robot.type=ardrone``), laid out as ``lerobot/robots/koch_follower``.

``ARDrone`` and ``ARDroneConfig`` load on first use, so that the ``protocol`` subpackage (which the
virtual drone uses) comes without LeRobot. ``lerobot_crash.plugin`` imports ``config_ardrone`` to
register the robot type.
"""

import importlib

_LAZY = {"ARDrone": "lerobot_crash.robots.ardrone.ardrone",
         "ARDroneConfig": "lerobot_crash.robots.ardrone.config_ardrone"}

__all__ = list(_LAZY)


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
