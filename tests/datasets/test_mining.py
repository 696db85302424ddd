"""Hard-negative mining: `collect --policy PATH` flies a saved crash classifier (loaded as LeRobot
loads it, fed as lerobot-eval feeds it) instead of straight lines, and records where it crashes."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.policies.factory import make_policy, make_pre_post_processors

import lerobot_crash.plugin  # noqa: F401  (registers crash_classifier)
from lerobot_crash.datasets.collect import CollectConfig, collect
from lerobot_crash.datasets.features import ACTION_KEY
from lerobot_crash.datasets.writer import read_episode_columns
from lerobot_crash.policies.crash_classifier import CrashClassifierConfig


@pytest.fixture(scope="module")
def checkpoint(collected, tmp_path_factory):
    """An (untrained) small crash classifier saved as lerobot-train saves one."""
    torch.manual_seed(0)
    meta = LeRobotDataset("local/test_crashes", root=collected[0]).meta
    config = CrashClassifierConfig(device="cpu", backbone="resnet18", pretrained_backbone_weights=None,
                                   input_size=(32, 32))
    policy = make_policy(config, ds_meta=meta)
    preprocessor, postprocessor = make_pre_post_processors(config, dataset_stats=meta.stats)
    path = tmp_path_factory.mktemp("policy") / "pretrained_model"
    policy.save_pretrained(path)
    preprocessor.save_pretrained(path)
    postprocessor.save_pretrained(path)
    return path, config


def test_the_policy_flies_the_runs_and_its_crashes_are_recorded(worlds, checkpoint, tmp_path):
    path, config = checkpoint
    out = tmp_path / "hard_negatives"
    summary = collect(CollectConfig(out=out, crashes=1, worlds=worlds[1], policy=str(path), workers=1,
                                    image_width=32, image_height=18), progress=False)
    assert summary["crashes"] == 1
    frames = LeRobotDataset("local/crash_indoor", root=out).hf_dataset.to_pandas()
    actions = np.stack(frames[ACTION_KEY].to_numpy())
    flown = actions[~frames["next.done"].to_numpy()]
    # Algorithm 2's commands: forward at beta or stopped, turning; never Algorithm 1's straight cruise.
    assert np.isclose(flown[:, :1], [config.beta, 0.0], atol=1e-6).any(axis=1).all()
    assert set(read_episode_columns(out)["crash/surface"]) <= {"wall", "glass", "chair", "frame"}


def test_a_policy_path_without_a_checkpoint_is_refused(tmp_path):
    with pytest.raises(ValueError, match="no config.json there"):
        CollectConfig(out=tmp_path / "x", policy=str(tmp_path))
