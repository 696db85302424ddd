"""What every policy config here shares: one frame in, one 4-float drone action out, no scheduler."""

from __future__ import annotations

from lerobot.configs import FeatureType, NormalizationMode
from lerobot.utils.constants import ACTION

# DESIGN.md's action: x.vel y.vel z.vel yaw.vel, fractions of the drone's maxima.
DRONE_ACTION_SHAPE = (4,)


def identity_normalization() -> dict[str, NormalizationMode]:
    """`normalization_mapping` for a policy that learns nothing: state in metres and radians, raw action."""
    return {name: NormalizationMode.IDENTITY for name in ("VISUAL", "STATE", "ENV", "ACTION")}


class DronePolicyConfigMixin:
    """Mixed into a `PreTrainedConfig` ahead of it: each action is decided from the current frame
    alone (no observation or action chunks, so no delta indices) at a constant learning rate."""

    def get_scheduler_preset(self) -> None:
        return None

    @property
    def observation_delta_indices(self) -> None:
        return None

    @property
    def action_delta_indices(self) -> None:
        return None

    @property
    def reward_delta_indices(self) -> None:
        return None

    def check_drone_action(self, policy_name: str) -> None:
        """Raise unless the output features are the drone's 4-float action."""
        action = self.output_features.get(ACTION)
        if action is None or action.type is not FeatureType.ACTION or tuple(action.shape) != DRONE_ACTION_SHAPE:
            raise ValueError(
                f"{policy_name} commands the 4-float action (x.vel, y.vel, z.vel, yaw.vel); the output "
                f"features are {self.output_features}. Evaluate it with --env.type=crash_indoor or train it on "
                "a crash dataset."
            )
