"""`--policy.type=best_straight`: importing this package registers it with LeRobot."""

from .configuration_best_straight import BestStraightConfig
from .modeling_best_straight import BestStraightPolicy
from .processor_best_straight import make_best_straight_pre_post_processors

__all__ = ["BestStraightConfig", "BestStraightPolicy", "make_best_straight_pre_post_processors"]
