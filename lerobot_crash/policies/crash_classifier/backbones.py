"""torchvision classifiers with their last layer replaced by a randomly initialised two-way one.

The paper (section III-C) starts from ImageNet-pretrained AlexNet and draws only the last fully
connected layer from a Gaussian. ImageNet weights are read from the torch hub cache, never fetched
(many robots and clusters have no internet): a missing file is reported with where to put it and how
to train from scratch instead, not as a network error mid-run.
"""

from __future__ import annotations

from pathlib import Path
from urllib.parse import urlparse

import torch
import torchvision
from torch import nn

# The paper's AlexNet, and two faster backbones for CPUs.
SUPPORTED_BACKBONES = ("alexnet", "resnet18", "mobilenet_v3_small")
# Smallest square input (px) each backbone's strides and pooling accept.
MIN_INPUT_PX = {"alexnet": 63, "resnet18": 16, "mobilenet_v3_small": 16}
# Caffe's standard deviation for a freshly drawn last layer (AlexNet's fc8), as the paper's
# Caffe-era fine-tuning used.
HEAD_INIT_STD = 0.01
# PyTorch's default batch-norm momentum. torchvision builds MobileNetV3 with 0.01, tuned for its
# 600-epoch ImageNet recipe: after the few thousand steps of a crash-dataset run its running
# statistics would still mostly be their initial values, and evaluation mode would see garbage.
BATCH_NORM_MOMENTUM = 0.1


def check_backbone(backbone: str, pretrained_weights: str | None) -> None:
    """Raise ValueError unless `backbone` is supported and `pretrained_weights` names its weights."""
    if backbone not in SUPPORTED_BACKBONES:
        raise ValueError(f"backbone {backbone!r} is not supported; choose one of {SUPPORTED_BACKBONES}.")
    if pretrained_weights is None:
        return
    expected = torchvision.models.get_model_weights(backbone)
    try:
        weights = torchvision.models.get_weight(pretrained_weights)
    except (ValueError, KeyError, AttributeError) as error:
        raise ValueError(
            f"pretrained_backbone_weights {pretrained_weights!r} is not a torchvision weights name; "
            f"for {backbone} use one of {[str(w) for w in expected]}, or null to train from scratch."
        ) from error
    if not isinstance(weights, expected):
        raise ValueError(
            f"pretrained_backbone_weights {pretrained_weights!r} do not fit backbone {backbone!r}; "
            f"use one of {[str(w) for w in expected]}, or null to train from scratch."
        )


def hub_checkpoint_path(pretrained_weights: str) -> Path:
    """Where torchvision looks for these weights before it tries to download them."""
    url = torchvision.models.get_weight(pretrained_weights).url
    return Path(torch.hub.get_dir()) / "checkpoints" / Path(urlparse(url).path).name


def make_backbone(backbone: str, pretrained_weights: str | None, num_classes: int = 2) -> nn.Module:
    """The backbone with ImageNet (or no) weights and a fresh `num_classes`-way last layer."""
    check_backbone(backbone, pretrained_weights)
    if pretrained_weights is not None:
        checkpoint = hub_checkpoint_path(pretrained_weights)
        if not checkpoint.is_file():
            url = torchvision.models.get_weight(pretrained_weights).url
            raise FileNotFoundError(
                f"The ImageNet weights {pretrained_weights} are not in the torch hub cache, and this policy "
                f"does not download them. Put {url} at {checkpoint} (torch.hub.get_dir() is "
                f"{torch.hub.get_dir()}; set TORCH_HOME to move it), or train from scratch with "
                "--policy.pretrained_backbone_weights=null."
            )
    model = torchvision.models.get_model(backbone, weights=pretrained_weights)
    for module in model.modules():
        if isinstance(module, nn.BatchNorm2d):
            module.momentum = BATCH_NORM_MOMENTUM
    _replace_last_linear(model, num_classes)
    # Kept in the default (contiguous) layout: channels_last makes AlexNet's three crops about 10 %
    # faster here, but its non-contiguous AdamW state cannot be written to LeRobot's safetensors
    # checkpoints.
    return model


def _replace_last_linear(model: nn.Module, num_classes: int) -> None:
    # Every supported torchvision classifier ends in one nn.Linear (AlexNet's classifier[6],
    # ResNet's fc, MobileNetV3's classifier[3]).
    name, last = [(n, m) for n, m in model.named_modules() if isinstance(m, nn.Linear)][-1]
    head = nn.Linear(last.in_features, num_classes)
    nn.init.normal_(head.weight, std=HEAD_INIT_STD)
    nn.init.zeros_(head.bias)
    parent_name, _, attribute = name.rpartition(".")
    setattr(model.get_submodule(parent_name), attribute, head)
