"""Backbones: ImageNet weights come from the torch hub cache or a clear error; the last layer is new."""

import pytest
import torch
import torchvision
from torch import nn

from lerobot_crash.policies.crash_classifier.backbones import hub_checkpoint_path, make_backbone


@pytest.fixture
def torch_home(tmp_path, monkeypatch):
    """An empty torch hub cache of our own."""
    monkeypatch.setenv("TORCH_HOME", str(tmp_path))
    return tmp_path


def test_missing_imagenet_weights_say_where_to_put_them_or_how_to_train_from_scratch(torch_home):
    with pytest.raises(FileNotFoundError) as raised:
        make_backbone("alexnet", "AlexNet_Weights.IMAGENET1K_V1")
    message = str(raised.value)
    expected = torch_home / "hub" / "checkpoints" / "alexnet-owt-7be5be79.pth"
    assert str(expected) in message
    assert "https://download.pytorch.org/models/alexnet-owt-7be5be79.pth" in message
    assert "--policy.pretrained_backbone_weights=null" in message


def test_imagenet_weights_are_read_from_the_torch_hub_cache(torch_home):
    cached = torchvision.models.resnet18().state_dict()  # stands in for ImageNet's file, same layout
    checkpoint = hub_checkpoint_path("ResNet18_Weights.IMAGENET1K_V1")
    assert checkpoint == torch_home / "hub" / "checkpoints" / "resnet18-f37072fd.pth"
    checkpoint.parent.mkdir(parents=True)
    torch.save(cached, checkpoint)
    model = make_backbone("resnet18", "ResNet18_Weights.IMAGENET1K_V1")
    assert torch.equal(model.conv1.weight, cached["conv1.weight"])
    assert torch.equal(model.layer4[1].conv2.weight, cached["layer4.1.conv2.weight"])


@pytest.mark.parametrize("backbone", ["alexnet", "resnet18", "mobilenet_v3_small"])
def test_last_layer_is_a_fresh_two_way_one(backbone):
    model = make_backbone(backbone, None).eval()
    last = [m for m in model.modules() if isinstance(m, nn.Linear)][-1]
    assert last.out_features == 2
    assert last.weight.std().item() == pytest.approx(0.01, rel=0.2)
    assert torch.count_nonzero(last.bias) == 0
    assert model(torch.rand(3, 3, 64, 64)).shape == (3, 2)


def test_batch_norm_statistics_follow_a_short_training_run():
    model = make_backbone("mobilenet_v3_small", None)
    assert {m.momentum for m in model.modules() if isinstance(m, nn.BatchNorm2d)} == {0.1}
