"""`--policy.type=map_oracle`: a planner that knows the floor plan and the true pose (an upper bound)."""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs import NormalizationMode, PreTrainedConfig
from lerobot.optim import AdamWConfig
from lerobot.utils.constants import OBS_ENV_STATE

from lerobot_crash.policies.drone_policy_config import DronePolicyConfigMixin, identity_normalization


@PreTrainedConfig.register_subclass("map_oracle")
@dataclass
class MapOracleConfig(DronePolicyConfigMixin, PreTrainedConfig):
    """Patrols the building on planned paths, flying from its current place to the place farthest
    from it, and on, with the true pose (`observation.environment_state`) and the floor plan (the
    env's task names it). Privileged: it stands in Table 1 where the paper had a human pilot.

    Velocities are fractions of the drone's maxima (3 m/s, 100 deg/s).
    """

    # Nothing is learned or normalised: the pose is used in metres and radians, the action is raw.
    normalization_mapping: dict[str, NormalizationMode] = field(default_factory=identity_normalization)
    # Grid cell size (m) of the planner's map of the floor plan.
    grid_resolution_m: float = 0.1
    # Paths keep the drone's centre this far (m) from everything: the hull's half-diagonal (0.34 m)
    # plus 1 cm, so it clears whichever way it faces; a gap of 0.7 m is a way through.
    min_clearance_m: float = 0.35
    # Below this clearance (m) a path costs more, so it keeps to the middle of a 2 m corridor.
    preferred_clearance_m: float = 1.0
    # Forward command on a straight: 0.4 x 3 m/s = 1.2 m/s, a careful indoor pilot's speed.
    speed: float = 0.4
    # The tracker steers toward the path point this far (m) ahead of the drone's place on the path.
    lookahead_m: float = 0.8
    # Yaw command per radian between the drone's heading and the path's direction: full yaw rate
    # from 0.6 rad (35 deg) off. The drone faces where it flies, so its camera looks ahead.
    yaw_gain: float = 1.6
    # Velocity (m/s) back toward the path per metre off it.
    cross_track_gain: float = 1.5
    # The control rate (Hz) it is flown at (crash_indoor's --env.fps), to turn true positions into
    # true velocities.
    fps: int = 10
    # How fast (1/s) it learns the drift of the drone's optical-flow odometry from the true motion
    # (the drone's own velocity loop cannot see it): a 3 s time constant, slower than the drone's
    # 0.5 s response, faster than the drift wanders.
    drift_gain: float = 0.3
    # The learnt drift (m/s) is kept within this.
    max_drift_mps: float = 1.0
    # Plan afresh when the drone is this far (m) from its path.
    replan_distance_m: float = 1.0
    # A goal is reached this close (m); the next goal is the place farthest from it.
    goal_tolerance_m: float = 0.6

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("fps", "drift_gain", "max_drift_mps", "grid_resolution_m", "min_clearance_m", "preferred_clearance_m", "lookahead_m",
                     "replan_distance_m", "goal_tolerance_m"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        if not 0.0 < self.speed <= 1.0:
            raise ValueError(f"speed {self.speed} is a fraction of the drone's top speed: (0, 1]")

    def validate_features(self) -> None:
        if OBS_ENV_STATE not in self.input_features:
            raise ValueError(
                f"map_oracle flies on the true pose ({OBS_ENV_STATE}), which only the simulator knows; "
                f"its input features are {sorted(self.input_features)}. Evaluate it with --env.type=crash_indoor."
            )
        self.check_drone_action("map_oracle")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=0.0)
