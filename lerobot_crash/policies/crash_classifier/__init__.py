"""`--policy.type=crash_classifier`: importing this package registers it with LeRobot."""

from .configuration_crash_classifier import CrashClassifierConfig
from .modeling_crash_classifier import CrashClassifierPolicy
from .processor_crash_classifier import make_crash_classifier_pre_post_processors

__all__ = ["CrashClassifierConfig", "CrashClassifierPolicy", "make_crash_classifier_pre_post_processors"]
