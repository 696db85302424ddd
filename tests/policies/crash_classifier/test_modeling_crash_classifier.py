"""The crash classifier policy on batches of a real LeRobotDataset, and flying with observations in the
env's (`pixels` / `agent_pos`) and the robot's (`observation.images.front`) formats."""

import numpy as np
import pytest
import torch
import torchvision

from lerobot.envs.utils import preprocess_observation
from lerobot.policies.utils import prepare_observation_for_inference

from lerobot_crash.policies.crash_classifier import CrashClassifierPolicy
from lerobot_crash.policies.crash_classifier.controller import ThreeCropController
from lerobot_crash.policies.crash_classifier.evaluation import evaluate_classifier

CAMERA = "observation.images.front"


def train(policy, preprocessor, batches, steps):
    optimizer = torch.optim.AdamW(policy.parameters(), lr=policy.config.optimizer_lr)
    losses = []
    policy.train()
    while len(losses) < steps:
        for batch in batches:
            loss, _ = policy.forward(preprocessor(batch))
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
            if len(losses) == steps:
                break
    policy.eval()
    return losses


def env_observation(n_envs: int, rng: np.random.Generator) -> dict:
    """What the `crash_indoor` env returns, batched by gymnasium's vector env."""
    return {
        "pixels": {"front": rng.integers(0, 256, (n_envs, 36, 64, 3), dtype=np.uint8)},
        "agent_pos": rng.normal(size=(n_envs, 11)).astype(np.float32),
    }


def test_forward_gives_a_finite_loss_and_per_class_accuracy(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    batch = next(iter(crash_batches(batch_size=24)))
    loss, output = policy.forward(preprocessor(batch))
    assert torch.isfinite(loss) and loss.requires_grad
    assert 0.0 <= output["accuracy_positive"] <= 1.0 and 0.0 <= output["accuracy_negative"] <= 1.0
    assert output["labelled_fraction"] == pytest.approx((batch["crash.label"] >= 0).float().mean().item())


def test_loss_falls_and_held_out_trajectories_are_classified(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    losses = train(policy, preprocessor, crash_batches(episodes=[0, 1, 2, 3], shuffle=True), steps=40)
    assert all(np.isfinite(losses))
    assert losses[0] == pytest.approx(np.log(2), abs=0.2)  # the fresh last layer starts near chance
    assert np.mean(losses[-8:]) < 0.5 * losses[0]
    held_out = evaluate_classifier(policy, preprocessor, crash_batches(episodes=[4, 5]).dataset)
    assert held_out.episodes == [4, 5]
    assert (held_out.n_positive, held_out.n_negative) == (8, 8)
    assert held_out.balanced_accuracy >= 0.85


def test_unlabelled_frames_do_not_count(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    policy.eval()
    batch = preprocessor(next(iter(crash_batches(batch_size=24))))
    loss, _ = policy.forward(batch)
    unlabelled = batch["crash.label"] == -1
    assert unlabelled.any()
    scrambled = dict(batch)
    scrambled[CAMERA] = batch[CAMERA].clone()
    scrambled[CAMERA][unlabelled] = torch.randn_like(batch[CAMERA][unlabelled])
    assert torch.allclose(policy.forward(scrambled)[0], loss)


def test_a_batch_without_labelled_frames_trains_nothing(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    batch = preprocessor(next(iter(crash_batches(batch_size=8))))
    batch["crash.label"] = torch.full_like(batch["crash.label"], -1)
    loss, output = policy.forward(batch)
    loss.backward()
    assert loss.item() == 0.0 and output["labelled_fraction"] == 0.0
    assert "accuracy_positive" not in output and "accuracy_negative" not in output


def test_both_classes_weigh_the_same_whatever_their_counts(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    policy.eval()
    batch = preprocessor(next(iter(crash_batches(batch_size=12))))  # episode 0: frame 0 positive, 11 negative
    pair = {CAMERA: batch[CAMERA][[0, 11]], "crash.label": batch["crash.label"][[0, 11]]}
    many_positives = {CAMERA: batch[CAMERA][[0, 0, 0, 11]], "crash.label": batch["crash.label"][[0, 0, 0, 11]]}
    assert pair["crash.label"].tolist() == [1, 0]
    assert torch.allclose(policy.forward(many_positives)[0], policy.forward(pair)[0])


def test_a_batch_without_crash_labels_says_how_to_keep_them(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    batch = preprocessor(next(iter(crash_batches(batch_size=4))))
    del batch["crash.label"]
    with pytest.raises(KeyError, match="make_crash_classifier_pre_post_processors"):
        policy.forward(batch)


def test_labels_outside_the_schema_are_refused(make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    batch = preprocessor(next(iter(crash_batches(batch_size=4))))
    batch["crash.label"] = torch.tensor([1, 0, 2, -1])
    with pytest.raises(ValueError, match=r"got \[2\]"):
        policy.forward(batch)


def test_select_action_flies_env_observations_through_lerobots_eval_preprocessing(make_tiny_policy):
    policy, preprocessor, postprocessor = make_tiny_policy()
    policy.eval()
    policy.reset()
    rng = np.random.default_rng(0)
    for _ in range(3):
        observation = preprocessor(preprocess_observation(env_observation(4, rng)))
        with torch.inference_mode():
            action = postprocessor(policy.select_action(observation))
        assert action.shape == (4, 4) and action.device.type == "cpu"
        assert all(x_vel in (0.0, pytest.approx(policy.config.beta)) for x_vel in action[:, 0].tolist())
        assert torch.all(action[:, 1:3] == 0.0) and torch.all(action[:, 3].abs() <= 1.0)


def test_select_action_flies_a_robot_observation(make_tiny_policy):
    policy, preprocessor, postprocessor = make_tiny_policy()
    policy.eval()
    frame = {CAMERA: np.random.default_rng(1).integers(0, 256, (360, 640, 3), dtype=np.uint8)}
    observation = preprocessor(prepare_observation_for_inference(frame, torch.device("cpu")))
    assert postprocessor(policy.select_action(observation)).shape == (1, 4)


def test_select_action_runs_algorithm_2_on_all_crops_of_all_environments_in_one_pass(make_tiny_policy):
    policy, preprocessor, _ = make_tiny_policy()
    policy.eval()
    observation = preprocessor(preprocess_observation(env_observation(5, np.random.default_rng(2))))
    passes = []
    handle = policy.model.register_forward_hook(lambda module, inputs, output: passes.append(inputs[0].shape[0]))
    action = policy.select_action(observation)
    handle.remove()
    assert passes == [15]
    probabilities = policy.view_probabilities(observation)
    config = policy.config
    expected = ThreeCropController(config.alpha, config.beta, config.yaw_gain, config.turn_rate)(probabilities)
    assert torch.allclose(action, expected)
    assert torch.allclose(probabilities[:, 1], policy.safe_probability(observation))


def test_reset_clears_every_environments_turning_state(make_tiny_policy):
    policy, preprocessor, _ = make_tiny_policy(alpha=0.999)  # an untrained net never clears this bar
    policy.eval()
    observation = preprocessor(preprocess_observation(env_observation(2, np.random.default_rng(3))))
    policy.select_action(observation)
    assert policy.controller.turning.abs().tolist() == [1.0, 1.0]
    policy.reset()
    assert policy.controller.turning is None


def test_save_and_load_round_trip_gives_identical_outputs(tmp_path, make_tiny_policy, crash_batches):
    policy, preprocessor, _ = make_tiny_policy()
    train(policy, preprocessor, crash_batches(shuffle=True), steps=2)  # batch-norm statistics move too
    policy.save_pretrained(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["config.json", "model.safetensors"]
    loaded = CrashClassifierPolicy.from_pretrained(tmp_path)
    assert loaded.config.input_size == policy.config.input_size
    batch = preprocessor(next(iter(crash_batches(batch_size=12))))
    assert torch.equal(loaded.view_probabilities(batch), policy.view_probabilities(batch))
    policy.reset()
    for _ in range(3):
        assert torch.equal(loaded.select_action(batch), policy.select_action(batch))


def test_a_trained_imagenet_policy_loads_without_the_imagenet_file(tmp_path, monkeypatch, make_tiny_policy):
    monkeypatch.setenv("TORCH_HOME", str(tmp_path / "torch"))
    checkpoint = tmp_path / "torch" / "hub" / "checkpoints" / "resnet18-f37072fd.pth"
    checkpoint.parent.mkdir(parents=True)
    torch.save(torchvision.models.resnet18().state_dict(), checkpoint)
    policy, preprocessor, _ = make_tiny_policy(pretrained_backbone_weights="ResNet18_Weights.IMAGENET1K_V1")
    policy.save_pretrained(tmp_path / "trained")
    checkpoint.unlink()  # another machine: the trained weights, but no ImageNet file
    loaded = CrashClassifierPolicy.from_pretrained(tmp_path / "trained")
    assert loaded.config.pretrained_backbone_weights == "ResNet18_Weights.IMAGENET1K_V1"
    images = {CAMERA: torch.randn(2, 3, 36, 64)}
    assert torch.equal(loaded.view_probabilities(images), policy.eval().view_probabilities(images))
