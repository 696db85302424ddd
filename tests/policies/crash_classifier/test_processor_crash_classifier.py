"""The preprocessor carries `crash.*` to `forward()` and normalises images as ImageNet pretraining did."""

import torch

from lerobot.datasets.lerobot_dataset import LeRobotDataset
from lerobot.lerobot_types import TransitionKey
from lerobot.policies.factory import make_pre_post_processors
from lerobot.processor import batch_to_transition, make_default_pre_post_processors
from lerobot.utils.constants import IMAGENET_STATS

from lerobot_crash.policies.crash_classifier.crash_processing import (
    crash_batch_to_transition,
    load_crash_preprocessor,
)

CAMERA = "observation.images.front"


def dataset_batch(crash_dataset, crash_batches):
    meta = LeRobotDataset(crash_dataset.repo_id, root=crash_dataset.root).meta
    return meta, next(iter(crash_batches(batch_size=24)))


def test_lerobots_factory_finds_the_crash_classifier_processors(make_tiny_policy):
    _, preprocessor, _ = make_tiny_policy()  # through make_pre_post_processors, as lerobot-train does
    assert preprocessor.to_transition is crash_batch_to_transition


def test_crash_keys_reach_forward_and_lerobots_default_drops_them(crash_dataset, crash_batches, make_tiny_policy):
    _, batch = dataset_batch(crash_dataset, crash_batches)
    policy, preprocessor, _ = make_tiny_policy()
    processed = preprocessor(dict(batch))
    assert torch.equal(processed["crash.label"], batch["crash.label"])
    assert torch.equal(processed["crash.frames_to_collision"], batch["crash.frames_to_collision"])
    assert torch.equal(processed["next.done"], batch["next.done"])

    default, _ = make_default_pre_post_processors(policy.config, None)
    assert "crash.label" not in default(dict(batch))


def test_the_label_travels_beside_the_observation_never_inside_it(crash_dataset, crash_batches):
    _, batch = dataset_batch(crash_dataset, crash_batches)
    transition = crash_batch_to_transition(batch)
    assert not any(key.startswith("crash.") for key in transition[TransitionKey.OBSERVATION])
    assert torch.equal(transition[TransitionKey.COMPLEMENTARY_DATA]["crash.label"], batch["crash.label"])
    assert transition[TransitionKey.OBSERVATION].keys() == batch_to_transition(batch)[TransitionKey.OBSERVATION].keys()


def test_images_are_normalised_with_imagenet_statistics_not_the_datasets(crash_dataset, crash_batches, make_tiny_policy):
    _, batch = dataset_batch(crash_dataset, crash_batches)
    _, preprocessor, _ = make_tiny_policy()
    mean, std = torch.tensor(IMAGENET_STATS["mean"]), torch.tensor(IMAGENET_STATS["std"])
    expected = (batch[CAMERA] - mean) / std
    assert torch.allclose(preprocessor(dict(batch))[CAMERA], expected, atol=1e-5)


def test_the_postprocessor_passes_raw_commands_through(make_tiny_policy):
    _, _, postprocessor = make_tiny_policy()
    action = torch.tensor([[0.2, 0.0, 0.0, -0.3], [0.0, 0.0, 0.0, 0.3]])
    assert torch.equal(postprocessor(action), action)


def test_a_saved_preprocessor_keeps_labels_when_loaded_for_training(
    tmp_path, crash_dataset, crash_batches, make_tiny_policy
):
    _, batch = dataset_batch(crash_dataset, crash_batches)
    policy, preprocessor, postprocessor = make_tiny_policy()
    preprocessor.save_pretrained(tmp_path)
    postprocessor.save_pretrained(tmp_path)
    reloaded = load_crash_preprocessor(tmp_path)
    processed = reloaded(dict(batch))
    assert torch.equal(processed["crash.label"], batch["crash.label"])
    assert torch.allclose(processed[CAMERA], preprocessor(dict(batch))[CAMERA])
    # LeRobot's own loader, as lerobot-eval and lerobot-rollout use it, normalises the same way.
    flying, _ = make_pre_post_processors(policy.config, pretrained_path=str(tmp_path))
    assert torch.allclose(flying(dict(batch))[CAMERA], processed[CAMERA])
