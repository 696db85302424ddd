"""The crash classifier policy: the paper's learner (section III-C) flown by Algorithm 2."""

from __future__ import annotations

import builtins
from pathlib import Path
from typing import Any, TypeVar

import torch
import torch.nn.functional as F  # noqa: N812
from torch import Tensor

from lerobot.configs import PreTrainedConfig
from lerobot.policies.pretrained import PreTrainedPolicy

from .backbones import make_backbone
from .configuration_crash_classifier import CrashClassifierConfig
from .controller import ThreeCropController
from .crash_processing import CRASH_LABEL, NEGATIVE, POSITIVE, UNLABELLED, backbone_image_stats
from .views import color_jitter, controller_views, full_view, training_views

T = TypeVar("T", bound="CrashClassifierPolicy")

# The keyword arguments `PreTrainedPolicy.from_pretrained` hands to the Hub when it loads a config.
_HUB_KWARGS = ("force_download", "resume_download", "proxies", "token", "cache_dir", "local_files_only", "revision")


class CrashClassifierPolicy(PreTrainedPolicy):
    """Binary classifier "is flying straight safe?" trained on crash trajectories; `select_action`
    runs Algorithm 2 on its left-crop, full-image and right-crop probabilities."""

    config_class = CrashClassifierConfig
    name = "crash_classifier"

    def __init__(
        self,
        config: CrashClassifierConfig,
        *,
        backbone_weights_from_checkpoint: bool = False,
        **kwargs: Any,
    ):
        """`kwargs` (dataset_stats, dataset_meta from `make_policy`) are not needed: the processor
        normalises. `backbone_weights_from_checkpoint` skips the ImageNet weights that a checkpoint's
        own weights would overwrite anyway, so a trained policy loads where ImageNet's are absent."""
        super().__init__(config)
        config.validate_features()
        self.model = make_backbone(
            config.backbone, None if backbone_weights_from_checkpoint else config.pretrained_backbone_weights
        )
        stats = backbone_image_stats(config.pretrained_backbone_weights)
        # The processor hands over normalised images; colour jitter works on [0, 1] ones.
        self.register_buffer("image_mean", stats["mean"], persistent=False)
        self.register_buffer("image_std", stats["std"], persistent=False)
        self.controller = ThreeCropController(config.alpha, config.beta, config.yaw_gain, config.turn_rate)

    @classmethod
    def from_pretrained(
        cls: builtins.type[T],
        pretrained_name_or_path: str | Path,
        *,
        config: PreTrainedConfig | None = None,
        **kwargs: Any,
    ) -> T:
        if config is None:
            hub_kwargs = {key: kwargs[key] for key in _HUB_KWARGS if key in kwargs}
            config = PreTrainedConfig.from_pretrained(pretrained_name_or_path, **hub_kwargs)
        return super().from_pretrained(
            pretrained_name_or_path, config=config, backbone_weights_from_checkpoint=True, **kwargs
        )

    def get_optim_params(self) -> dict:
        return self.parameters()

    def reset(self) -> None:
        """Forget every drone's turning state (LeRobot calls this when the environments reset)."""
        self.controller.reset()

    def view_probabilities(self, batch: dict[str, Tensor]) -> Tensor:
        """(B, 3) P(L), P(S), P(R): P(positive) of the left crop, full image and right crop, all crops
        of all environments in one forward pass."""
        views = controller_views(self._images(batch), self.config.input_size, self.config.crop_width_fraction)
        probabilities = self.model(views.flatten(0, 1)).softmax(dim=-1)[:, POSITIVE]
        return probabilities.view(-1, 3)

    def safe_probability(self, batch: dict[str, Tensor]) -> Tensor:
        """(B,) P(flying straight is safe) from the full image, the controller's P(S)."""
        views = full_view(self._images(batch), self.config.input_size, self.config.crop_width_fraction)
        return self.model(views).softmax(dim=-1)[:, POSITIVE]

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """(B, 4) [x.vel, y.vel, z.vel, yaw.vel] from Algorithm 2."""
        return self.controller(self.view_probabilities(batch))

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """(B, 1, 4): the controller reacts to every frame, so a chunk is one action."""
        return self.select_action(batch).unsqueeze(1)

    def forward(self, batch: dict[str, Tensor]) -> tuple[Tensor, dict[str, float]]:
        """Negative log-likelihood of the two-way softmax on the labelled frames, the two classes
        weighted equally whatever their counts in the batch; accuracy per class for the logs."""
        labels = self._labels(batch)
        labelled = labels != UNLABELLED
        output = {"labelled_fraction": labelled.float().mean().item()}
        if not labelled.any():
            return torch.zeros((), device=labels.device, requires_grad=True), output
        images, labels = self._images(batch)[labelled], labels[labelled]
        if self.training:
            views = self._augmented_views(images)
        else:
            views = full_view(images, self.config.input_size, self.config.crop_width_fraction)
        logits = self.model(views)
        nll = F.cross_entropy(logits, labels, reduction="none")
        correct = logits.argmax(dim=-1) == labels
        class_losses = []
        for label, name in ((POSITIVE, "accuracy_positive"), (NEGATIVE, "accuracy_negative")):
            of_class = labels == label
            if of_class.any():
                class_losses.append(nll[of_class].mean())
                output[name] = correct[of_class].float().mean().item()
        return torch.stack(class_losses).mean(), output

    def _augmented_views(self, images: Tensor) -> Tensor:
        config = self.config
        views = training_views(
            images, config.input_size, config.crop_width_fraction, config.train_crop_prob, config.flip_prob
        )
        unit_range = color_jitter(views * self.image_std + self.image_mean, config.color_jitter)
        return (unit_range - self.image_mean) / self.image_std

    def _images(self, batch: dict[str, Tensor]) -> Tensor:
        key = self.config.image_key
        if key not in batch:
            raise KeyError(f"the batch has no {key!r}; it has {sorted(batch)}.")
        images = batch[key]
        return images.unsqueeze(0) if images.ndim == 3 else images

    def _labels(self, batch: dict[str, Tensor]) -> Tensor:
        if CRASH_LABEL not in batch:
            raise KeyError(
                f"the batch has no {CRASH_LABEL!r}. Train on a crash dataset (DESIGN.md's schema) and "
                "preprocess with make_crash_classifier_pre_post_processors, which carries crash.* "
                "through; LeRobot rebuilds a saved preprocessor (--resume, --policy.path) with its "
                "default converter, which drops it, so start training with --policy.type=crash_classifier."
            )
        # A (1,) int feature reads back as a 0-d tensor per frame, so a batch is (B,) or (B, 1).
        labels = batch[CRASH_LABEL].reshape(-1).long()
        valid = (labels == POSITIVE) | (labels == NEGATIVE) | (labels == UNLABELLED)
        if not valid.all():
            raise ValueError(
                f"{CRASH_LABEL} must be 1 (positive), 0 (negative) or -1 (unlabelled); got "
                f"{sorted(set(labels[~valid].tolist()))}."
            )
        return labels

