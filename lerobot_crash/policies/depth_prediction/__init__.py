"""`--policy.type=depth_prediction`: importing this package registers it with LeRobot."""

from .configuration_depth_prediction import DepthPredictionConfig
from .modeling_depth_prediction import DepthPredictionPolicy
from .processor_depth_prediction import make_depth_prediction_pre_post_processors

__all__ = ["DepthPredictionConfig", "DepthPredictionPolicy", "make_depth_prediction_pre_post_processors"]
