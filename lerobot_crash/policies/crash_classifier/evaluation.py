"""Held-out accuracy of a trained crash classifier, on episodes its training never saw.

lerobot-train logs `accuracy_positive` / `accuracy_negative` on the training batches and, with
`--dataset.eval_split` and `--eval_steps`, only `eval_loss` on the held-out episodes: the mean of
per-batch losses over batches of consecutive frames, so a batch of one class weighs as much as a
mixed one. This reads a checkpoint's `train_config.json`, rebuilds exactly the split LeRobot trained
with (its own `make_train_eval_datasets`), or takes the episodes to judge, and reports per-class
accuracy of P(S) > 0.5 on the full image and the NLL over all labelled frames:

    python -m lerobot_crash.policies.crash_classifier.evaluation \
        --policy.path=outputs/train/crash/checkpoints/last/pretrained_model
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import torch

from lerobot.configs.train import TrainPipelineConfig
from lerobot.datasets.factory import make_train_eval_datasets
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from .crash_processing import CRASH_LABEL, NEGATIVE, POSITIVE, load_crash_preprocessor
from .modeling_crash_classifier import CrashClassifierPolicy


@dataclass(frozen=True)
class ClassifierAccuracy:
    episodes: list[int]
    n_positive: int
    n_negative: int
    accuracy_positive: float
    accuracy_negative: float
    nll: float  # mean negative log-likelihood per labelled frame

    @property
    def balanced_accuracy(self) -> float:
        return (self.accuracy_positive + self.accuracy_negative) / 2

    def report(self) -> str:
        return "\n".join(
            [
                f"held-out episodes: {self.episodes}",
                f"labelled frames: {self.n_positive} positive, {self.n_negative} negative",
                f"accuracy: positive {self.accuracy_positive:.3f}, negative {self.accuracy_negative:.3f}, "
                f"balanced {self.balanced_accuracy:.3f}",
                f"nll: {self.nll:.4f}",
            ]
        )


@torch.no_grad()
def evaluate_classifier(
    policy: CrashClassifierPolicy, preprocessor, dataset: LeRobotDataset, batch_size: int = 64
) -> ClassifierAccuracy:
    """Per-class accuracy and NLL of `policy` on the labelled frames of `dataset`."""
    policy.eval()
    camera_keys = dataset.meta.camera_keys
    counts = {POSITIVE: [0, 0], NEGATIVE: [0, 0]}  # label -> [frames, correct]
    nll_sum = 0.0
    for batch in torch.utils.data.DataLoader(dataset, batch_size=batch_size, shuffle=False):
        for key in camera_keys:
            # The dataset returns uint8 frames, which lerobot-train scales the same way.
            if batch[key].dtype == torch.uint8:
                batch[key] = batch[key].float() / 255.0
        batch = preprocessor(batch)
        labels = batch[CRASH_LABEL].reshape(-1).long()
        labelled = labels >= 0
        if not labelled.any():
            continue
        p_safe = policy.safe_probability({policy.config.image_key: batch[policy.config.image_key][labelled]})
        labels = labels[labelled]
        p_label = torch.where(labels == POSITIVE, p_safe, 1.0 - p_safe)
        nll_sum += -p_label.clamp_min(1e-12).log().sum().item()
        for label in (POSITIVE, NEGATIVE):
            of_class = labels == label
            counts[label][0] += int(of_class.sum())
            counts[label][1] += int((p_label[of_class] > 0.5).sum())
    n_labelled = counts[POSITIVE][0] + counts[NEGATIVE][0]
    if n_labelled == 0:
        raise ValueError(f"episodes {dataset.episodes} hold no labelled frame ({CRASH_LABEL} 0 or 1).")
    return ClassifierAccuracy(
        episodes=list(dataset.episodes) if dataset.episodes is not None else list(range(dataset.num_episodes)),
        n_positive=counts[POSITIVE][0],
        n_negative=counts[NEGATIVE][0],
        accuracy_positive=counts[POSITIVE][1] / counts[POSITIVE][0] if counts[POSITIVE][0] else math.nan,
        accuracy_negative=counts[NEGATIVE][1] / counts[NEGATIVE][0] if counts[NEGATIVE][0] else math.nan,
        nll=nll_sum / n_labelled,
    )


def heldout_dataset(
    train_config: TrainPipelineConfig, episodes: list[int] | None = None, root: Path | None = None
) -> LeRobotDataset:
    """`episodes` of the training dataset, or the episodes its `--dataset.eval_split` held out."""
    dataset_config = dataclasses.replace(train_config.dataset, root=root or train_config.dataset.root)
    if episodes is not None:
        return LeRobotDataset(dataset_config.repo_id, root=dataset_config.root, episodes=episodes, return_uint8=True)
    if dataset_config.eval_split == 0.0:
        raise ValueError(
            "this policy was trained without --dataset.eval_split, so no episodes were held out: pass "
            "--episodes with episodes it did not train on (e.g. those left out of --dataset.episodes)."
        )
    _, eval_dataset = make_train_eval_datasets(dataclasses.replace(train_config, dataset=dataset_config))
    return eval_dataset


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lerobot_crash.policies.crash_classifier.evaluation",
        description="Per-class accuracy of a trained crash classifier on held-out episodes.",
    )
    parser.add_argument(
        "--policy.path", dest="policy_path", type=Path, required=True,
        help="a checkpoint's pretrained_model directory (with train_config.json)",
    )  # fmt: skip
    parser.add_argument("--episodes", type=int, nargs="+", help="episodes to judge (default: the eval split)")
    parser.add_argument("--dataset.root", dest="dataset_root", type=Path, help="where the dataset is now")
    parser.add_argument("--batch_size", type=int, default=64)
    parser.add_argument("--device", help="default: the policy's device")
    args = parser.parse_args(argv)

    if not (args.policy_path / "train_config.json").is_file():
        parser.error(f"{args.policy_path} has no train_config.json: pass a checkpoint's pretrained_model directory.")
    train_config = TrainPipelineConfig.from_pretrained(args.policy_path)
    dataset = heldout_dataset(train_config, args.episodes, args.dataset_root)
    policy = CrashClassifierPolicy.from_pretrained(args.policy_path)
    device = args.device or policy.config.device
    policy.to(device)
    preprocessor = load_crash_preprocessor(args.policy_path, device=device)
    print(evaluate_classifier(policy, preprocessor, dataset, args.batch_size).report())
    return 0


if __name__ == "__main__":
    sys.exit(main())
