"""`make_best_straight_pre_post_processors`, found by LeRobot's factory by naming convention."""

from __future__ import annotations

from typing import Any

import torch

from lerobot.processor import PolicyAction, PolicyProcessorPipeline, make_default_pre_post_processors

from .configuration_best_straight import BestStraightConfig


def make_best_straight_pre_post_processors(
    config: BestStraightConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """LeRobot's default pipelines; every feature is identity-normalised, so no statistics are needed."""
    return make_default_pre_post_processors(config, dataset_stats)
