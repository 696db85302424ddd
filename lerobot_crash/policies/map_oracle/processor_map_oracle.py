"""`make_map_oracle_pre_post_processors`, found by LeRobot's factory by naming convention."""

from __future__ import annotations

from typing import Any

import torch

from lerobot.processor import PolicyAction, PolicyProcessorPipeline, make_default_pre_post_processors

from .configuration_map_oracle import MapOracleConfig


def make_map_oracle_pre_post_processors(
    config: MapOracleConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None = None,
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """LeRobot's default pipelines; every feature is identity-normalised, so no statistics are needed."""
    return make_default_pre_post_processors(config, dataset_stats)
