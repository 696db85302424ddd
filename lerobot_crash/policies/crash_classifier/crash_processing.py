"""What every policy trained on the crash dataset shares: its keys, a preprocessor that keeps them, and
image normalisation matched to a torchvision backbone's pretraining.

LeRobot's `batch_to_transition` keeps only `observation.*`, `action`, `next.*` and a fixed list of
bookkeeping keys, so `crash.label` and `crash.frames_to_collision` would never reach `forward()`.
`crash_batch_to_transition` puts them in the transition's complementary data, which LeRobot's
`transition_to_batch` already flattens back into the batch; that is LeRobot's supported way
(a pipeline's own `to_transition` / `to_output`) and leaves the label out of the observation, where
a policy could learn from it. The baselines (`best_straight`, `depth_prediction`, ...) build their
processors with `make_crash_policy_processors` too.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
import torchvision

from lerobot.configs import FeatureType, PreTrainedConfig
from lerobot.lerobot_types import EnvTransition, PolicyAction, TransitionKey
from lerobot.processor import (
    PolicyProcessorPipeline,
    batch_to_transition,
    make_default_policy_processor_steps,
    policy_action_to_transition,
    transition_to_batch,
    transition_to_policy_action,
)
from lerobot.utils.constants import (
    IMAGENET_STATS,
    POLICY_POSTPROCESSOR_DEFAULT_NAME,
    POLICY_PREPROCESSOR_DEFAULT_NAME,
)

CRASH_PREFIX = "crash."
CRASH_LABEL = "crash.label"
CRASH_FRAMES_TO_COLLISION = "crash.frames_to_collision"
# DESIGN.md's `crash.label` values.
POSITIVE = 1  # among the first N+ frames of a trajectory: flying straight is safe
NEGATIVE = 0  # among the last N- frames, collision included: flying straight hits something
UNLABELLED = -1  # the middle of the trajectory, which the paper ignores


def crash_batch_to_transition(batch: dict[str, Any]) -> EnvTransition:
    """LeRobot's `batch_to_transition`, plus every `crash.*` key carried as complementary data."""
    transition = batch_to_transition(batch)
    crash = {key: value for key, value in batch.items() if key.startswith(CRASH_PREFIX)}
    if crash:
        transition[TransitionKey.COMPLEMENTARY_DATA] = {
            **(transition[TransitionKey.COMPLEMENTARY_DATA] or {}),
            **crash,
        }
    return transition


def backbone_image_stats(pretrained_weights: str | None) -> dict[str, torch.Tensor]:
    """Per-channel mean and std, shaped (3, 1, 1), that the backbone's pretraining normalised with.

    `pretrained_weights` is a torchvision weights name such as "AlexNet_Weights.IMAGENET1K_V1";
    a backbone trained from scratch (None) uses ImageNet's statistics, LeRobot's usual choice.
    """
    if pretrained_weights is None:
        mean, std = IMAGENET_STATS["mean"], IMAGENET_STATS["std"]
    else:
        preset = torchvision.models.get_weight(pretrained_weights).transforms()
        mean = [[[value]] for value in preset.mean]
        std = [[[value]] for value in preset.std]
    return {
        "mean": torch.tensor(mean, dtype=torch.float32),
        "std": torch.tensor(std, dtype=torch.float32),
    }


def make_crash_policy_processors(
    config: PreTrainedConfig,
    dataset_stats: dict[str, dict[str, torch.Tensor]] | None,
    image_stats: dict[str, torch.Tensor],
) -> tuple[
    PolicyProcessorPipeline[dict[str, Any], dict[str, Any]],
    PolicyProcessorPipeline[PolicyAction, PolicyAction],
]:
    """LeRobot's default policy steps (rename, batch, device, normalise; unnormalise, cpu) with
    `crash.*` carried through and every camera normalised with `image_stats` instead of the dataset's.
    """
    stats = {key: dict(value) for key, value in (dataset_stats or {}).items()}
    for key, feature in config.input_features.items():
        if feature.type is FeatureType.VISUAL:
            stats[key] = {**stats.get(key, {}), **image_stats}
    steps = make_default_policy_processor_steps(config, stats)
    preprocessor = PolicyProcessorPipeline[dict[str, Any], dict[str, Any]](
        steps=[steps.rename_observations, steps.add_batch_dim, steps.to_device, steps.normalize],
        name=POLICY_PREPROCESSOR_DEFAULT_NAME,
        to_transition=crash_batch_to_transition,
        to_output=transition_to_batch,
    )
    postprocessor = PolicyProcessorPipeline[PolicyAction, PolicyAction](
        steps=[steps.unnormalize, steps.to_cpu],
        name=POLICY_POSTPROCESSOR_DEFAULT_NAME,
        to_transition=policy_action_to_transition,
        to_output=transition_to_policy_action,
    )
    return preprocessor, postprocessor


def load_crash_preprocessor(
    pretrained_path: str | Path, device: str | None = None
) -> PolicyProcessorPipeline[dict[str, Any], dict[str, Any]]:
    """A saved preprocessor, rebuilt with `crash_batch_to_transition` so labels reach the policy, its
    tensors sent to `device` (default: the device it was saved with).

    LeRobot's own loader (`make_pre_post_processors(pretrained_path=...)`) rebuilds it with the default
    converter, which is right for flying and evaluation but drops the labels.
    """
    return PolicyProcessorPipeline.from_pretrained(
        str(pretrained_path),
        config_filename=f"{POLICY_PREPROCESSOR_DEFAULT_NAME}.json",
        overrides={"device_processor": {"device": device}} if device else {},
        to_transition=crash_batch_to_transition,
        to_output=transition_to_batch,
    )
