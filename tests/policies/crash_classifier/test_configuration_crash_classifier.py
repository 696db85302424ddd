"""`--policy.type=crash_classifier`: the paper's choices by default, and a clear word on a bad value."""

import pytest

from lerobot.configs import FeatureType, NormalizationMode, PolicyFeature, PreTrainedConfig

import lerobot_crash.plugin  # noqa: F401
from lerobot_crash.policies.crash_classifier import CrashClassifierConfig


def test_registered_with_lerobot_under_its_type_name():
    assert PreTrainedConfig.get_choice_class("crash_classifier") is CrashClassifierConfig


def test_defaults_are_the_papers_imagenet_alexnet():
    config = CrashClassifierConfig(device="cpu")
    assert config.backbone == "alexnet"
    assert config.pretrained_backbone_weights == "AlexNet_Weights.IMAGENET1K_V1"
    assert config.input_size == (224, 224)
    assert 0.5 <= config.crop_width_fraction < 1.0
    assert 0.0 < config.alpha < 1.0


def test_commands_go_out_raw_and_images_are_normalised():
    mapping = CrashClassifierConfig(device="cpu").normalization_mapping
    assert mapping["ACTION"] is NormalizationMode.IDENTITY
    assert mapping["VISUAL"] is NormalizationMode.MEAN_STD


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"backbone": "vgg16"}, "not supported"),
        ({"backbone": "resnet18"}, "do not fit backbone 'resnet18'"),
        ({"pretrained_backbone_weights": "AlexNet_Weights.NOPE"}, "not a torchvision weights name"),
        ({"input_size": (32, 32)}, "at least 63 px for alexnet"),
        ({"crop_width_fraction": 0.4}, "miss what lies straight ahead"),
        ({"crop_width_fraction": 1.0}, r"\[0.5, 1\)"),
        ({"alpha": 1.0}, "alpha"),
        ({"beta": 0.0}, "beta"),
        ({"turn_rate": 1.5}, "turn_rate"),
        ({"yaw_gain": -1.0}, "safer side"),
        ({"train_crop_prob": 2.0}, "train_crop_prob"),
    ],
)
def test_bad_values_are_refused_with_what_to_do(overrides, message):
    with pytest.raises(ValueError, match=message):
        CrashClassifierConfig(device="cpu", **overrides)


def test_features_need_one_camera_and_a_four_float_action():
    camera = PolicyFeature(FeatureType.VISUAL, (3, 36, 64))
    action = {"action": PolicyFeature(FeatureType.ACTION, (4,))}
    CrashClassifierConfig(
        device="cpu", input_features={"observation.images.front": camera}, output_features=action
    ).validate_features()
    with pytest.raises(ValueError, match="exactly one camera"):
        CrashClassifierConfig(device="cpu", input_features={}, output_features=action).validate_features()
    with pytest.raises(ValueError, match="4-float action"):
        CrashClassifierConfig(
            device="cpu",
            input_features={"observation.images.front": camera},
            output_features={"action": PolicyFeature(FeatureType.ACTION, (6,))},
        ).validate_features()
