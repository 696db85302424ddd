"""`--policy.type=depth_prediction`: the paper's strong baseline (section IV-A), a monocular depth
network and a controller that flies toward the deepest part of its depth map."""

from __future__ import annotations

from dataclasses import dataclass, field

from lerobot.configs import NormalizationMode, PreTrainedConfig
from lerobot.optim import AdamWConfig

from lerobot_crash.policies.drone_policy_config import DronePolicyConfigMixin

# The depth camera's key in the depth dataset (LeRobot's depth-map camera feature, `is_depth_map`).
DEPTH_KEY = "observation.images.front_depth"
DEPTH_UNITS_M = {"m": 1.0, "mm": 0.001}


@PreTrainedConfig.register_subclass("depth_prediction")
@dataclass
class DepthPredictionConfig(DronePolicyConfigMixin, PreTrainedConfig):
    """RGB image -> metric depth map (trained on RGB-D pairs whose depth sees through glass, as a
    structured-light sensor's does), then: fly forward toward the deepest direction of the image's
    horizon band; when what lies straight ahead is close, stop and turn in place to the deeper side.

    Velocities are fractions of the drone's maxima (3 m/s, 100 deg/s); the flying constants match
    the crash classifier's, so the two differ in what they see, not in how they fly.
    """

    # Images go in as [0, 1] pixels and are standardised inside the network with ImageNet's
    # statistics; the depth target is used in metres.
    normalization_mapping: dict[str, NormalizationMode] = field(
        default_factory=lambda: {
            "VISUAL": NormalizationMode.IDENTITY,
            "STATE": NormalizationMode.IDENTITY,
            "ACTION": NormalizationMode.IDENTITY,
        }
    )
    # The depth target among the input features; every other camera is the RGB input (one).
    depth_key: str = DEPTH_KEY
    # Unit the dataset hands the depth in: LeRobot's default for depth maps (`--dataset.depth_output_unit`).
    depth_unit: str = "mm"
    # (height, width) the RGB image is resized to: the simulator's 128 x 72 front camera.
    input_size: tuple[int, int] = (72, 128)
    # Channels of the encoder's four stride-2 stages (the decoder mirrors them, with skips).
    channels: tuple[int, ...] = (16, 32, 64, 96)
    # Depths beyond this (m) are clipped: a corridor's far end is "far" either way.
    max_depth_m: float = 20.0
    # Depths below this (m) are clipped (nothing is nearer than the hull's nose).
    min_depth_m: float = 0.1

    # Forward command while flying: 0.2 x 3 m/s = 0.6 m/s, the crash classifier's beta.
    beta: float = 0.2
    # Yaw command per radian toward the deepest direction (at most 0.5: 50 deg/s).
    yaw_gain: float = 1.0
    # Yaw command while turning in place: 30 deg/s, the crash classifier's turn rate.
    turn_rate: float = 0.3
    # Stop and turn when the nearest depth straight ahead is under this (m): at 0.6 m/s and 0.5 s
    # of lag the drone needs 0.3 m to stop, plus its 0.26 m half-length and a margin.
    stop_depth_m: float = 1.2
    # Fly on once the way ahead is this deep (m) again (hysteresis, so it does not dither).
    clear_depth_m: float = 2.0
    # "Straight ahead": this central fraction of the image's width (the hull's width at ~1 m).
    centre_fraction: float = 0.3
    # The horizon band: this central fraction of the image's height, where obstacles at flying
    # height are (above it the ceiling, below it the floor).
    band_fraction: float = 1 / 3

    # Training augmentation: share of frames mirrored left-right (image and depth together), and
    # brightness / contrast each scaled by a factor from [1 - j, 1 + j].
    flip_prob: float = 0.5
    color_jitter: float = 0.2
    optimizer_lr: float = 1e-3
    optimizer_weight_decay: float = 1e-4

    def __post_init__(self) -> None:
        super().__post_init__()
        self.input_size = tuple(self.input_size)
        self.channels = tuple(self.channels)
        if self.depth_unit not in DEPTH_UNITS_M:
            raise ValueError(f"depth_unit must be one of {sorted(DEPTH_UNITS_M)}, got {self.depth_unit!r}")
        if len(self.input_size) != 2 or min(self.input_size) < 16:
            raise ValueError(f"input_size {self.input_size} must be (height, width), both at least 16 px")
        if not 0 < self.min_depth_m < self.max_depth_m:
            raise ValueError(f"need 0 < min_depth_m < max_depth_m, got {self.min_depth_m}, {self.max_depth_m}")
        if not 0 < self.stop_depth_m < self.clear_depth_m:
            raise ValueError(f"need 0 < stop_depth_m < clear_depth_m, got {self.stop_depth_m}, {self.clear_depth_m}")
        for name in ("beta", "turn_rate"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(f"{name} {getattr(self, name)} is a fraction of the drone's maximum: (0, 1]")
        for name in ("centre_fraction", "band_fraction"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValueError(f"{name} {getattr(self, name)} is a fraction of the image: (0, 1]")

    @property
    def image_key(self) -> str:
        """The RGB camera the network looks through."""
        return next(key for key in self.image_features if key != self.depth_key)

    def validate_features(self) -> None:
        rgb = [key for key in self.image_features if key != self.depth_key]
        if len(rgb) != 1:
            raise ValueError(f"depth_prediction looks through exactly one RGB camera; got {rgb or 'none'} besides "
                             f"the depth target {self.depth_key}")
        self.check_drone_action("depth_prediction")

    def get_optimizer_preset(self) -> AdamWConfig:
        return AdamWConfig(lr=self.optimizer_lr, weight_decay=self.optimizer_weight_decay)
