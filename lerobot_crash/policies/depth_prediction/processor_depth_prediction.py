"""`make_depth_prediction_pre_post_processors`, found by LeRobot's factory by naming convention."""

from __future__ import annotations

from typing import Any

import torch

from lerobot.processor import PolicyAction, PolicyProcessorPipeline, make_default_pre_post_processors

from .configuration_depth_prediction import DepthPredictionConfig


def make_depth_prediction_pre_post_processors(
    config: DepthPredictionConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """LeRobot's default pipelines. The depth target is an `observation.images.*` key, so LeRobot's
    own converter carries it to `forward()`; every feature is identity-normalised (the network
    standardises its input itself), so a checkpoint needs no dataset statistics."""
    return make_default_pre_post_processors(config, dataset_stats)
