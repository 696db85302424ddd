"""`--policy.type=crash_classifier`: the paper's learner (section III-C) and its controller (Algorithm 2)."""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs import NormalizationMode, PreTrainedConfig
from lerobot.optim import AdamWConfig

from lerobot_crash.policies.drone_policy_config import DronePolicyConfigMixin

from .backbones import MIN_INPUT_PX, check_backbone


@PreTrainedConfig.register_subclass("crash_classifier")
@dataclass
class CrashClassifierConfig(DronePolicyConfigMixin, PreTrainedConfig):
    """Image -> P(flying straight is safe), flown with the paper's three-crop controller.

    Velocities are fractions of the drone's maxima (DESIGN.md's action contract: the simulated
    AR.Drone flies 3 m/s at full tilt and yaws 100 deg/s). The paper gives no values for the
    controller's constants; the defaults below say where each comes from.
    """

    # Images are normalised with the backbone's pretraining statistics (the processor swaps them in);
    # the action is the raw velocity command and the state is not used.
    normalization_mapping: dict[str, NormalizationMode] = field(
        default_factory=lambda: {
            "VISUAL": NormalizationMode.MEAN_STD,
            "STATE": NormalizationMode.IDENTITY,
            "ACTION": NormalizationMode.IDENTITY,
        }
    )

    # The paper's network: AlexNet with ImageNet weights and a new two-way last layer.
    backbone: str = "alexnet"
    # torchvision weights read from the torch hub cache (the name ACT uses); null trains from scratch.
    pretrained_backbone_weights: str | None = "AlexNet_Weights.IMAGENET1K_V1"
    # (height, width) in px every view is resized to: AlexNet's ImageNet input.
    input_size: tuple[int, int] = (224, 224)
    # The left crop is this leftmost fraction of the width, the right crop the rightmost: 0.5625
    # (= 9/16) cuts a square from the drone's 16:9 frame, and any value >= 0.5 keeps the image centre
    # (what lies straight ahead) inside every training crop, so crops keep their frame's label.
    crop_width_fraction: float = 0.5625

    # Algorithm 2. alpha: fly forward while P(S) > alpha, the classifier's own decision boundary.
    alpha: float = 0.5
    # beta: forward command while flying straight, 0.2 x 3 m/s = 0.6 m/s, about the paper's
    # average speed (Table 1: 54 m in 120 s on NSH 4th floor).
    beta: float = 0.2
    # Yaw command per unit of P(L) - P(R) while flying forward: at most half the yaw rate, 50 deg/s.
    yaw_gain: float = 0.5
    # Yaw command while stopped and turning in place: 30 deg/s, one degree per frame at 30 fps.
    turn_rate: float = 0.3

    # Training augmentation, matched to what the controller feeds at test time: this share of frames
    # is shown as a crop of `crop_width_fraction` at a random position instead of the full image.
    train_crop_prob: float = 0.5
    # Share of training frames mirrored left-right (mirroring keeps "straight is safe" true).
    flip_prob: float = 0.5
    # Brightness, contrast and saturation each scaled by a factor drawn from [1 - j, 1 + j].
    color_jitter: float = 0.3

    # AdamW at a fine-tuning rate for a pretrained AlexNet; weight decay is Caffe AlexNet's.
    optimizer_lr: float = 1e-4
    optimizer_weight_decay: float = 5e-4

    def __post_init__(self) -> None:
        super().__post_init__()
        check_backbone(self.backbone, self.pretrained_backbone_weights)
        self.input_size = tuple(self.input_size)
        if len(self.input_size) != 2 or min(self.input_size) < MIN_INPUT_PX[self.backbone]:
            raise ValueError(
                f"input_size {self.input_size} must be (height, width) with both at least "
                f"{MIN_INPUT_PX[self.backbone]} px for {self.backbone}."
            )
        if not 0.5 <= self.crop_width_fraction < 1.0:
            raise ValueError(
                f"crop_width_fraction {self.crop_width_fraction} must be in [0.5, 1): below 0.5 a crop can "
                "miss what lies straight ahead, at 1 the crops are the full image."
            )
        if not 0.0 < self.alpha < 1.0:
            raise ValueError(f"alpha {self.alpha} is a probability threshold and must be in (0, 1).")
        for name in ("beta", "turn_rate"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(f"{name} {getattr(self, name)} is a fraction of the drone's maximum: (0, 1].")
        if self.yaw_gain < 0.0:
            raise ValueError(f"yaw_gain {self.yaw_gain} must be >= 0 (it turns toward the safer side).")
        for name in ("train_crop_prob", "flip_prob"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} {getattr(self, name)} is a probability and must be in [0, 1].")
        if not 0.0 <= self.color_jitter < 1.0:
            raise ValueError(f"color_jitter {self.color_jitter} must be in [0, 1).")

    @property
    def image_key(self) -> str:
        """The one camera the classifier looks through."""
        return next(iter(self.image_features))

    def validate_features(self) -> None:
        if len(self.image_features) != 1:
            raise ValueError(
                "crash_classifier looks through exactly one camera (observation.images.front); got "
                f"{sorted(self.image_features) or 'none'} among the input features."
            )
        self.check_drone_action("crash_classifier")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=self.optimizer_lr, weight_decay=self.optimizer_weight_decay)
