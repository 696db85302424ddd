"""Registers this plugin's LeRobot types (robot, teleoperator, policies, env) by importing them.

LeRobot's config classes register themselves with `draccus.ChoiceRegistry` when their module is
imported; LeRobot imports `lerobot_env_crash` at start-up, which imports this module.
"""

from lerobot_crash.policies import crash_classifier  # noqa: F401
from lerobot_crash.envs import configs  # noqa: F401
from lerobot_crash.robots.ardrone import config_ardrone  # noqa: F401
from lerobot_crash.teleoperators import drone_keyboard  # noqa: F401
from lerobot_crash.policies import best_straight, depth_prediction, map_oracle  # noqa: F401
