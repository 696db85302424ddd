"""What the network sees: the controller's three views and training views drawn to match them.

Both go through the same resampling. The image is first resized (antialiased) to a "wide" strip of
height h whose width is w / crop_width_fraction, so a crop of crop_width_fraction of the width is
exactly w columns of it; the full view is that strip resized to (h, w). Training crops are slices of
the strip at random offsets, so the network trains on the very pixels it judges at test time.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F  # noqa: N812
from torch import Tensor

# ITU-R BT.601 luma weights, torchvision's choice for greyscale.
_LUMA = (0.299, 0.587, 0.114)


def _wide_strip(images: Tensor, input_size: tuple[int, int], crop_width_fraction: float) -> Tensor:
    height, width = input_size
    wide_width = max(width + 1, round(width / crop_width_fraction))
    return F.interpolate(images, size=(height, wide_width), mode="bilinear", antialias=True, align_corners=False)


def _resize(images: Tensor, input_size: tuple[int, int]) -> Tensor:
    return F.interpolate(images, size=input_size, mode="bilinear", antialias=True, align_corners=False)


def controller_views(images: Tensor, input_size: tuple[int, int], crop_width_fraction: float) -> Tensor:
    """(B, C, H, W) -> (B, 3, C, h, w): the left crop, the full image and the right crop (Algorithm 2)."""
    width = input_size[1]
    wide = _wide_strip(images, input_size, crop_width_fraction)
    return torch.stack([wide[..., :width], _resize(wide, input_size), wide[..., -width:]], dim=1)


def full_view(images: Tensor, input_size: tuple[int, int], crop_width_fraction: float) -> Tensor:
    """(B, C, H, W) -> (B, C, h, w): the controller's full view alone."""
    return _resize(_wide_strip(images, input_size, crop_width_fraction), input_size)


def training_views(
    images: Tensor,
    input_size: tuple[int, int],
    crop_width_fraction: float,
    crop_prob: float,
    flip_prob: float,
) -> Tensor:
    """(B, C, H, W) -> (B, C, h, w): per frame, a crop at a random position (with probability
    `crop_prob`) or the full view, mirrored left-right with probability `flip_prob`."""
    batch, channels = images.shape[:2]
    height, width = input_size
    wide = _wide_strip(images, input_size, crop_width_fraction)
    offsets = torch.randint(0, wide.shape[-1] - width + 1, (batch,), device=images.device)
    columns = (offsets[:, None] + torch.arange(width, device=images.device))[:, None, None, :]
    crops = wide.gather(-1, columns.expand(batch, channels, height, width))
    take_crop = (torch.rand(batch, device=images.device) < crop_prob)[:, None, None, None]
    views = torch.where(take_crop, crops, _resize(wide, input_size))
    flip = (torch.rand(batch, device=images.device) < flip_prob)[:, None, None, None]
    return torch.where(flip, views.flip(-1), views)


def color_jitter(images: Tensor, strength: float) -> Tensor:
    """Scale brightness, contrast and saturation of each RGB image in [0, 1] by its own random factors
    drawn from [1 - strength, 1 + strength] (torchvision's ColorJitter, per frame and batched)."""
    if strength == 0.0:
        return images
    batch = images.shape[0]

    def factors() -> Tensor:
        return (1.0 + strength * (2.0 * torch.rand(batch, 1, 1, 1, device=images.device) - 1.0)).to(images.dtype)

    luma = torch.tensor(_LUMA, device=images.device, dtype=images.dtype)[None, :, None, None]
    images = (images * factors()).clamp(0.0, 1.0)
    mean_grey = (images * luma).sum(1, keepdim=True).mean((2, 3), keepdim=True)
    images = (mean_grey + (images - mean_grey) * factors()).clamp(0.0, 1.0)
    grey = (images * luma).sum(1, keepdim=True)
    return (grey + (images - grey) * factors()).clamp(0.0, 1.0)
