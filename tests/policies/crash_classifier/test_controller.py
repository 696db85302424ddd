"""Algorithm 2 on hand-made probabilities P(L), P(S), P(R).

Actions are [x.vel, y.vel, z.vel, yaw.vel]; yaw > 0 turns left (REP-103).
"""

import pytest
import torch

from lerobot_crash.policies.crash_classifier.controller import ThreeCropController

ALPHA, BETA, YAW_GAIN, TURN_RATE = 0.6, 0.2, 0.5, 0.3


def controller() -> ThreeCropController:
    return ThreeCropController(alpha=ALPHA, beta=BETA, yaw_gain=YAW_GAIN, turn_rate=TURN_RATE)


def probs(*rows) -> torch.Tensor:
    return torch.tensor(rows, dtype=torch.float32)


def test_safe_straight_flies_forward_at_beta_turning_toward_the_safer_right():
    action = controller()(probs([0.2, 0.9, 0.8]))
    x_vel, y_vel, z_vel, yaw_vel = action[0].tolist()
    assert x_vel == pytest.approx(BETA)
    assert y_vel == 0.0 and z_vel == 0.0
    assert yaw_vel == pytest.approx(YAW_GAIN * (0.2 - 0.8))  # negative: right
    assert yaw_vel < 0


def test_safe_straight_turns_toward_the_safer_left_with_positive_yaw():
    yaw_vel = controller()(probs([0.7, 0.9, 0.1]))[0, 3].item()
    assert yaw_vel == pytest.approx(YAW_GAIN * 0.6) and yaw_vel > 0


def test_equal_sides_fly_dead_straight():
    assert controller()(probs([0.5, 0.9, 0.5]))[0].tolist() == pytest.approx([BETA, 0.0, 0.0, 0.0])


def test_unsafe_straight_stops_and_turns_in_place_toward_the_safer_side():
    right = controller()(probs([0.1, 0.3, 0.7]))[0].tolist()
    left = controller()(probs([0.7, 0.3, 0.1]))[0].tolist()
    assert right == pytest.approx([0.0, 0.0, 0.0, -TURN_RATE])
    assert left == pytest.approx([0.0, 0.0, 0.0, TURN_RATE])


def test_alpha_itself_is_not_safe_enough():
    assert controller()(probs([0.1, ALPHA, 0.9]))[0, 0].item() == 0.0


def test_keeps_turning_the_chosen_way_until_straight_is_safe_then_flies_forward():
    c = controller()
    assert c(probs([0.1, 0.2, 0.9]))[0, 3].item() == pytest.approx(-TURN_RATE)
    # Mid-turn the sides swap, but the paper's inner loop only watches P(S): it keeps turning right.
    assert c(probs([0.9, 0.4, 0.1]))[0].tolist() == pytest.approx([0.0, 0.0, 0.0, -TURN_RATE])
    # P(S) recovers: forward again in the same frame, yaw from the crops once more.
    resumed = c(probs([0.6, 0.8, 0.4]))[0].tolist()
    assert resumed == pytest.approx([BETA, 0.0, 0.0, YAW_GAIN * 0.2])
    # A later stop picks its side afresh.
    assert c(probs([0.9, 0.1, 0.2]))[0, 3].item() == pytest.approx(TURN_RATE)


def test_each_environment_keeps_its_own_turning_state():
    c = controller()
    c(probs([0.1, 0.2, 0.9], [0.9, 0.2, 0.1], [0.5, 0.9, 0.5]))
    actions = c(probs([0.9, 0.3, 0.1], [0.1, 0.3, 0.9], [0.5, 0.9, 0.5]))
    assert actions[:, 3].tolist() == pytest.approx([-TURN_RATE, TURN_RATE, 0.0])
    assert actions[:, 0].tolist() == pytest.approx([0.0, 0.0, BETA])


def test_reset_forgets_the_turning_direction():
    c = controller()
    c(probs([0.1, 0.2, 0.9]))
    c.reset()
    assert c(probs([0.9, 0.2, 0.1]))[0, 3].item() == pytest.approx(TURN_RATE)


def test_yaw_command_stays_within_the_action_range():
    c = ThreeCropController(alpha=0.5, beta=1.0, yaw_gain=5.0, turn_rate=1.0)
    assert c(probs([0.0, 0.9, 1.0]))[0, 3].item() == -1.0


def test_a_different_number_of_environments_without_reset_is_refused():
    c = controller()
    c(probs([0.1, 0.9, 0.1], [0.1, 0.9, 0.1]))
    with pytest.raises(ValueError, match="call reset"):
        c(probs([0.1, 0.9, 0.1]))


def test_wrong_probability_shape_is_refused():
    with pytest.raises(ValueError, match=r"\(batch, 3\)"):
        controller()(torch.rand(2, 2))
