"""The drone's signs against REP-103, in one place (as ardrone_autonomy converts navdata)."""

import math

import pytest

from lerobot_crash.robots.ardrone.protocol import frames


def test_forward_left_up_turn_left_become_pitch_down_roll_left_climb_anticlockwise():
    assert frames.pcmd_from_action(1.0, 0.0, 0.0, 0.0) == (-0.0, -1.0, 0.0, -0.0)  # pitch < 0: forward
    assert frames.pcmd_from_action(0.0, 1.0, 0.0, 0.0)[0] == -1.0  # roll < 0: left
    assert frames.pcmd_from_action(0.0, 0.0, 1.0, 0.0)[2] == 1.0  # gaz > 0: up
    assert frames.pcmd_from_action(0.0, 0.0, 0.0, 1.0)[3] == -1.0  # yaw < 0: anticlockwise
    assert frames.action_from_pcmd(*frames.pcmd_from_action(0.1, -0.2, 0.3, -0.4)) == (0.1, -0.2, 0.3, -0.4)


def test_drone_frame_vectors_are_forward_right_down():
    assert frames.vector_to_rep103(1.0, 2.0, -1000.0) == (1.0, -2.0, 1000.0)  # resting accelerometer
    assert frames.vector_from_rep103(*frames.vector_to_rep103(1.0, 2.0, 3.0)) == (1.0, 2.0, 3.0)


def test_angles_nose_up_and_clockwise_are_negative_in_rep103():
    roll, pitch, yaw = frames.angles_to_rep103(theta_mdeg=10_000.0, phi_mdeg=5_000.0, psi_mdeg=90_000.0)
    assert roll == pytest.approx(math.radians(5)) and pitch == pytest.approx(math.radians(-10))
    assert yaw == pytest.approx(math.radians(-90))
    theta, phi, psi = frames.angles_from_rep103(roll, pitch, yaw)
    assert (theta, phi, psi) == pytest.approx((10_000.0, 5_000.0, 90_000.0))
    assert frames.angles_from_rep103(0.0, 0.0, math.radians(190))[2] == pytest.approx(170_000.0)  # wrapped
