"""What the network sees: the controller's three views and the training views drawn like them."""

import pytest
import torch

from lerobot_crash.policies.crash_classifier.views import (
    color_jitter,
    controller_views,
    full_view,
    training_views,
)

SIZE = (16, 16)


def halves(batch: int = 1) -> torch.Tensor:
    """A 36x64 frame, red on the left half and blue on the right."""
    image = torch.zeros(batch, 3, 36, 64)
    image[:, 0, :, :32] = 1.0
    image[:, 2, :, 32:] = 1.0
    return image


def column_ramp(batch: int) -> torch.Tensor:
    """Every pixel's value is its column's position across the width, 0 at the left to 1 at the right."""
    return torch.linspace(0.0, 1.0, 640).expand(batch, 3, 36, 640).clone()


def test_controller_views_are_left_crop_full_image_and_right_crop():
    views = controller_views(halves(), SIZE, crop_width_fraction=0.5)
    assert views.shape == (1, 3, 3, *SIZE)
    left, full, right = views[0]
    assert left[0].mean() > 0.95 and left[2].mean() < 0.05
    assert right[2].mean() > 0.95 and right[0].mean() < 0.05
    assert full[0, :, :7].mean() > 0.95 and full[2, :, 9:].mean() > 0.95


def test_controller_crops_cover_their_fraction_of_the_width():
    left, full, right = controller_views(column_ramp(1), (16, 64), crop_width_fraction=0.5625)[0]
    assert left[0, 0, -1].item() == pytest.approx(0.5625, abs=0.02)
    assert right[0, 0, 0].item() == pytest.approx(1 - 0.5625, abs=0.02)
    assert full[0, 0, 0].item() == pytest.approx(0.0, abs=0.02)
    assert full[0, 0, -1].item() == pytest.approx(1.0, abs=0.02)


def test_the_full_view_alone_is_the_controllers_middle_view():
    images = torch.rand(2, 3, 36, 64)
    assert torch.equal(full_view(images, SIZE, 0.6), controller_views(images, SIZE, 0.6)[:, 1])


def test_without_crops_or_flips_training_sees_the_controllers_full_view():
    images = torch.rand(4, 3, 36, 64)
    assert torch.equal(training_views(images, SIZE, 0.6, crop_prob=0.0, flip_prob=0.0), full_view(images, SIZE, 0.6))


def test_flipped_training_views_are_mirrored():
    images = torch.rand(4, 3, 36, 64)
    flipped = training_views(images, SIZE, 0.6, crop_prob=0.0, flip_prob=1.0)
    assert torch.equal(flipped, full_view(images, SIZE, 0.6).flip(-1))


def test_training_crops_have_the_crop_width_at_varied_positions_always_keeping_the_centre():
    torch.manual_seed(0)
    crops = training_views(column_ramp(64), (16, 64), 0.5625, crop_prob=1.0, flip_prob=0.0)[:, 0, 0]
    left_edge, right_edge = crops[:, 0], crops[:, -1]
    assert (right_edge - left_edge).min() > 0.5 and (right_edge - left_edge).max() < 0.6
    assert (left_edge <= 0.5).all() and (right_edge >= 0.5).all()
    assert left_edge.min() < 0.05 and right_edge.max() > 0.95  # the controller's own crops among them
    assert len(set(left_edge.round(decimals=3).tolist())) > 10


def test_color_jitter_changes_each_frame_differently_and_stays_in_range():
    torch.manual_seed(0)
    images = torch.rand(1, 3, 8, 8).expand(6, 3, 8, 8)
    jittered = color_jitter(images, 0.3)
    assert jittered.min() >= 0.0 and jittered.max() <= 1.0
    assert not torch.allclose(jittered[0], jittered[1])
    assert torch.equal(color_jitter(images, 0.0), images)


def test_color_jitter_keeps_greys_grey():
    grey = torch.full((4, 3, 8, 8), 0.4)
    jittered = color_jitter(grey, 0.3)
    assert torch.allclose(jittered[:, 0], jittered[:, 1]) and torch.allclose(jittered[:, 1], jittered[:, 2])
