"""The depth-prediction baseline: a small encoder-decoder from RGB to log depth, flown by a
controller that heads for the deepest part of the predicted depth map."""

from __future__ import annotations

import math
from typing import Any

import torch
import torch.nn.functional as F  # noqa: N812
from torch import Tensor, nn

from lerobot.policies.pretrained import PreTrainedPolicy
from lerobot.utils.constants import IMAGENET_STATS

from lerobot_crash.envs.sim.scene import FRONT_CAMERA_FOVY_DEG

from .configuration_depth_prediction import DEPTH_UNITS_M, DepthPredictionConfig

# Horizontal half field of view (rad) of the drone's 16:9 front camera.
HALF_HFOV_RAD = math.atan(math.tan(math.radians(FRONT_CAMERA_FOVY_DEG) / 2) * 16 / 9)


def _block(c_in: int, c_out: int, stride: int) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, stride=stride, padding=1, bias=False),
                         nn.BatchNorm2d(c_out), nn.ReLU(inplace=True))


class DepthNet(nn.Module):
    """(B, 3, H, W) standardised RGB -> (B, 1, H/2, W/2) log depth (log metres): four stride-2
    encoder stages, a decoder that upsamples back to half resolution with skip connections."""

    def __init__(self, channels: tuple[int, ...]):
        super().__init__()
        widths = (3, *channels)
        self.down = nn.ModuleList(_block(a, b, 2) for a, b in zip(widths[:-1], widths[1:]))
        self.up = nn.ModuleList(_block(widths[k + 1] + widths[k], widths[k], 1) for k in range(len(channels) - 1, 0, -1))
        self.head = nn.Conv2d(widths[1], 1, 1)

    def forward(self, x: Tensor) -> Tensor:
        skips = []
        for stage in self.down:
            x = stage(x)
            skips.append(x)
        for stage, skip in zip(self.up, reversed(skips[:-1])):
            x = F.interpolate(x, size=skip.shape[-2:], mode="bilinear", align_corners=False)
            x = stage(torch.cat([x, skip], dim=1))
        return self.head(x)


class DeepestDirectionController:
    """Depth map -> action, for a batch of drones; keeps each one's turning direction (0 while flying).

    The horizon band's nearest depth per column is the free distance in that direction. Ahead (the
    central columns) closer than `stop_depth_m`: stop and turn in place toward the deeper half of
    the image until ahead is deeper than `clear_depth_m`. Otherwise fly forward at beta, yawing
    toward the deepest direction (columns averaged over a window as wide as "ahead").
    """

    def __init__(self, config: DepthPredictionConfig):
        self.config = config
        self.turning: Tensor | None = None

    def reset(self) -> None:
        self.turning = None

    def free_distance(self, depth_m: Tensor) -> Tensor:
        """(B, 1, h, w) depth (m) -> (B, w) nearest depth of each column's horizon band."""
        height = depth_m.shape[-2]
        band = max(1, round(height * self.config.band_fraction))
        top = (height - band) // 2
        return depth_m[:, 0, top: top + band].amin(dim=1)

    def __call__(self, depth_m: Tensor) -> Tensor:
        c = self.config
        free = self.free_distance(depth_m)
        batch, width = free.shape
        centre = max(1, round(width * c.centre_fraction))
        left0 = (width - centre) // 2
        ahead = free[:, left0: left0 + centre].amin(dim=1)
        # Column k looks at this angle, positive to the left (REP-103 yaw).
        x = (torch.arange(width, device=free.device, dtype=free.dtype) + 0.5) / width * 2 - 1
        angles = -torch.atan(x * math.tan(HALF_HFOV_RAD))
        smooth = F.avg_pool1d(free[:, None], centre, stride=1, padding=centre // 2, count_include_pad=False)[:, 0, :width]
        toward = angles[smooth.argmax(dim=1)]
        left_deeper = free[:, : width // 2].mean(dim=1) > free[:, width - width // 2:].mean(dim=1)
        if self.turning is None or self.turning.shape != ahead.shape:
            self.turning = torch.zeros_like(ahead)
        blocked = torch.where(self.turning != 0, ahead < c.clear_depth_m, ahead < c.stop_depth_m)
        side = torch.where(left_deeper, 1.0, -1.0).to(ahead.dtype)
        self.turning = torch.where(blocked, torch.where(self.turning != 0, self.turning, side), 0.0)
        zero = torch.zeros_like(ahead)
        x_vel = torch.where(blocked, zero, torch.full_like(ahead, c.beta))
        yaw_vel = torch.where(blocked, self.turning * c.turn_rate, (c.yaw_gain * toward).clamp(-0.5, 0.5))
        return torch.stack([x_vel, zero, zero, yaw_vel], dim=1)


class DepthPredictionPolicy(PreTrainedPolicy):
    """Monocular depth (trained with `lerobot-train` on RGB-D pairs) flown toward the deepest direction."""

    config_class = DepthPredictionConfig
    name = "depth_prediction"

    def __init__(self, config: DepthPredictionConfig, **kwargs: Any):
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.model = DepthNet(config.channels)
        self.register_buffer("image_mean", torch.tensor(IMAGENET_STATS["mean"], dtype=torch.float32), persistent=False)
        self.register_buffer("image_std", torch.tensor(IMAGENET_STATS["std"], dtype=torch.float32), persistent=False)
        self.controller = DeepestDirectionController(config)

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self) -> None:
        self.controller.reset()

    def _images(self, batch: dict[str, Tensor]) -> Tensor:
        key = self.config.image_key
        if key not in batch:
            raise ValueError(f"depth_prediction looks through {key}; the batch has {sorted(batch)}")
        images = batch[key]
        if tuple(images.shape[-2:]) != self.config.input_size:
            images = F.interpolate(images, size=self.config.input_size, mode="bilinear", antialias=True,
                                   align_corners=False)
        return images

    def predict_depth(self, images: Tensor) -> Tensor:
        """(B, 3, H, W) [0, 1] RGB -> (B, 1, H/2, W/2) depth (m)."""
        log_depth = self.model((images - self.image_mean) / self.image_std)
        return log_depth.exp().clamp(self.config.min_depth_m, self.config.max_depth_m)

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict]:
        """L1 loss on log depth against the depth camera's frame (resized to the network's output)."""
        c = self.config
        if c.depth_key not in batch:
            raise ValueError(f"training depth_prediction needs the depth target {c.depth_key} in the dataset; "
                             f"the batch has {sorted(batch)}")
        images = self._images(batch)
        target = batch[c.depth_key].float() * DEPTH_UNITS_M[c.depth_unit]
        if self.training:
            flip = torch.rand(len(images), device=images.device) < c.flip_prob
            images = torch.where(flip[:, None, None, None], images.flip(-1), images)
            target = torch.where(flip[:, None, None, None], target.flip(-1), target)
            gain = 1 + (torch.rand(len(images), 2, device=images.device) * 2 - 1) * c.color_jitter
            mean = images.mean(dim=(1, 2, 3), keepdim=True)
            images = ((images - mean) * gain[:, 0, None, None, None] + mean * gain[:, 1, None, None, None]).clamp(0, 1)
        log_depth = self.model((images - self.image_mean) / self.image_std)
        # The nearest surface in each output cell is what matters for flying: min-pool the target.
        target = -F.adaptive_max_pool2d(-target, log_depth.shape[-2:])
        target = target.clamp(c.min_depth_m, c.max_depth_m).log()
        loss = (log_depth - target).abs().mean()
        return loss, {"l1_log_depth": loss.item()}

    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        return self.select_action(batch).unsqueeze(1)

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        return self.controller(self.predict_depth(self._images(batch)))
