"""Learning to Fly by Crashing, as a LeRobot plugin.

Importing this package is cheap; `lerobot_crash.plugin` registers the LeRobot types.
"""

__version__ = "0.1.0"
