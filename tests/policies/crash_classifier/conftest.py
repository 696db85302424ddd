"""A crash classifier small enough to train in seconds on two CPU cores, made by LeRobot's factory."""

from __future__ import annotations

import pytest
import torch

from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.policies.factory import make_policy, make_pre_post_processors

import lerobot_crash.plugin  # noqa: F401  (registers crash_classifier, as LeRobot's CLIs do)
from lerobot_crash.policies.crash_classifier import CrashClassifierConfig

# ResNet-18 from scratch on 32x32 views: the tiny dataset's wall-ahead cue survives the resize.
TINY = {"backbone": "resnet18", "pretrained_backbone_weights": None, "input_size": (32, 32), "optimizer_lr": 1e-3}


def tiny_config(**overrides) -> CrashClassifierConfig:
    return CrashClassifierConfig(device="cpu", **{**TINY, **overrides})


@pytest.fixture
def make_tiny_policy(crash_dataset):
    """(policy, preprocessor, postprocessor) from LeRobot's `make_policy` / `make_pre_post_processors`."""

    def make(**overrides):
        torch.manual_seed(0)
        meta = LeRobotDataset(crash_dataset.repo_id, root=crash_dataset.root).meta
        config = tiny_config(**overrides)
        policy = make_policy(config, ds_meta=meta)
        preprocessor, postprocessor = make_pre_post_processors(config, dataset_stats=meta.stats)
        return policy, preprocessor, postprocessor

    return make


@pytest.fixture
def crash_batches(crash_dataset):
    """`batches(episodes, batch_size, shuffle)`: DataLoader batches of the tiny dataset, images in [0, 1]
    as lerobot-train hands them to the preprocessor."""

    def batches(episodes=None, batch_size=16, shuffle=False):
        dataset = LeRobotDataset(crash_dataset.repo_id, root=crash_dataset.root, episodes=episodes)
        return torch.utils.data.DataLoader(dataset, batch_size=batch_size, shuffle=shuffle)

    return batches
