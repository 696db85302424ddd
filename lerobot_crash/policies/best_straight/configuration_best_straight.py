"""`--policy.type=best_straight`: the paper's weak baseline, an open-loop straight line in the best
(oracle) direction from each start pose (section IV-A)."""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs import NormalizationMode, PreTrainedConfig
from lerobot.optim import AdamWConfig
from lerobot.utils.constants import OBS_ENV_STATE, OBS_STATE

from lerobot_crash.policies.drone_policy_config import DronePolicyConfigMixin, identity_normalization


@PreTrainedConfig.register_subclass("best_straight")
@dataclass
class BestStraightConfig(DronePolicyConfigMixin, PreTrainedConfig):
    """At the start of a run, tries every heading from the start pose in the simulator's geometry and
    keeps the one with the longest free straight flight (the paper's oracle choice); turns to it on
    the drone's own heading estimate, then flies straight ahead without looking, until the run ends.

    It reads the true pose (`observation.environment_state`) once, to know where it starts, and the
    floor plan the env's task names; after that only the drone's own yaw estimate.
    """

    # Nothing is learned or normalised: the state is read in radians, the action is raw.
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=identity_normalization)
    # Forward command: 0.33 x 3 m/s = 1 m/s, the paper's best-straight speed (Table 1: 3.3 m in 3 s,
    # 6.2 m in 6.6 s).
    speed: float = 0.33
    # Headings tried (deg apart) around the full circle.
    heading_step_deg: float = 1.0
    # Each heading is scored by three parallel rays, the centre and each side of the hull
    # (0.45 m wide): a gap narrower than the drone is no way through.
    hull_width_m: float = 0.45
    # Yaw command per radian of heading error while turning to the chosen heading.
    yaw_gain: float = 1.6
    # The turn is done when the drone's heading estimate is within this many degrees.
    heading_tolerance_deg: float = 2.0

    def __post_init__(self) -> None:
        super().__post_init__()
        if not 0.0 < self.speed <= 1.0:
            raise ValueError(f"speed {self.speed} is a fraction of the drone's top speed: (0, 1]")
        if not 0.0 < self.heading_step_deg <= 90.0:
            raise ValueError(f"heading_step_deg must be in (0, 90], got {self.heading_step_deg}")
        for name in ("hull_width_m", "yaw_gain", "heading_tolerance_deg"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")

    def validate_features(self) -> None:
        missing = [key for key in (OBS_ENV_STATE, OBS_STATE) if key not in self.input_features]
        if missing:
            raise ValueError(
                f"best_straight needs {missing} (the start pose, and the drone's own heading estimate); its "
                f"input features are {sorted(self.input_features)}. Evaluate it with --env.type=crash_indoor."
            )
        self.check_drone_action("best_straight")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=0.0)
