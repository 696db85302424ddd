"""`make_crash_classifier_pre_post_processors`, found by LeRobot's factory by naming convention
(`configuration_crash_classifier` -> `processor_crash_classifier`)."""

from __future__ import annotations

from typing import Any

import torch

from lerobot.processor import PolicyAction, PolicyProcessorPipeline

from .configuration_crash_classifier import CrashClassifierConfig
from .crash_processing import backbone_image_stats, make_crash_policy_processors


def make_crash_classifier_pre_post_processors(
    config: CrashClassifierConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """LeRobot's default policy pipelines with `crash.*` carried through to `forward()` and the camera
    normalised with the backbone's pretraining statistics (ImageNet's)."""
    return make_crash_policy_processors(
        config, dataset_stats, backbone_image_stats(config.pretrained_backbone_weights)
    )
