"""The paper's labels and the segmentation of flights at each collision, on arrays whose answer is
known."""

import numpy as np
import pytest

from lerobot_crash.datasets.features import NEGATIVE, POSITIVE, STATE_INDEX, UNLABELED
from lerobot_crash.datasets.labels import LabelingConfig, label_trajectory, segment_flight

HOVER_STATE = np.zeros(11, dtype=np.float32)
HOVER_STATE[STATE_INDEX["z.acc"]] = 9.81
STRAIGHT = [0.33, 0.0, 0.0, 0.01]
BACK_OFF = [-0.2, 0.0, 0.0, 0.0]
TURN = [0.0, 0.0, 0.0, 1.0]
RETURN = [-0.4, 0.1, 0.0, 0.0]


def test_first_n_positive_last_n_negative_the_middle_unlabeled():
    labels = label_trajectory(25, n_positive=10, n_negative=8)
    assert labels.label.tolist() == [POSITIVE] * 10 + [UNLABELED] * 7 + [NEGATIVE] * 8
    assert labels.frames_to_collision.tolist() == list(range(24, -1, -1))
    assert labels.done.tolist() == [False] * 24 + [True]
    assert labels.label.dtype == np.int64 and labels.frames_to_collision.dtype == np.int64


def test_a_trajectory_of_exactly_n_plus_and_n_minus_has_no_middle():
    assert label_trajectory(20, 10, 10).label.tolist() == [POSITIVE] * 10 + [NEGATIVE] * 10


def test_a_trajectory_too_short_to_split_gets_no_labels():
    assert label_trajectory(19, 10, 10) is None


def test_the_defaults_come_from_seconds_of_flight_at_the_dataset_rate():
    labeling = LabelingConfig()
    assert (labeling.n_positive(10), labeling.n_negative(10)) == (10, 10)
    assert (labeling.n_positive(30), labeling.n_negative(30)) == (30, 30)
    info = labeling.info(10, ["train_00"])
    assert info["n_positive"] == 10 and info["collision_threshold_m_s2"] == 10.0 and info["worlds"] == ["train_00"]


@pytest.mark.parametrize("bad", [{"positive_s": 0}, {"negative_s": -1}, {"collision_threshold": 0}])
def test_nonsense_labeling_parameters_are_refused(bad):
    with pytest.raises(ValueError, match="must be > 0"):
        LabelingConfig(**bad)


def _flight(pieces):
    """States and actions of a made-up flight: (n frames, action, horizontal jolt or 0) pieces."""
    states, actions = [], []
    for n, action, jolt in pieces:
        for _ in range(n):
            state = HOVER_STATE.copy()
            state[STATE_INDEX["x.acc"]] = -jolt
            states.append(state)
            actions.append(action)
    return np.array(states), np.array(actions, dtype=np.float32)


def test_a_flight_with_k_collisions_gives_k_trajectories_from_run_start_to_hit():
    pieces = [(30, [0, 0, 0, 0], 0),  # take-off and hover
              (5, TURN, 0)]
    expected = []
    for run in (25, 40, 12):
        start = sum(n for n, _, _ in pieces)
        pieces += [(run, STRAIGHT, 0), (1, BACK_OFF, 60.0), (1, BACK_OFF, 30.0),  # the hit and a bounce
                   (9, BACK_OFF, 0), (20, RETURN, 0), (8, TURN, 0)]
        expected.append((start, start + run))
    states, actions = _flight(pieces)
    assert segment_flight(states, actions, threshold=10.0) == expected


def test_hits_while_returning_turning_or_hovering_are_not_trajectories():
    states, actions = _flight([(10, STRAIGHT, 0), (5, RETURN, 0), (1, RETURN, 50.0), (5, TURN, 0),
                               (1, TURN, 40.0), (3, [0, 0, 0, 0], 0), (1, [0, 0, 0, 0], 45.0)])
    assert segment_flight(states, actions, threshold=10.0) == []


def test_free_flight_below_the_threshold_is_no_collision():
    states, actions = _flight([(50, STRAIGHT, 4.0), (1, BACK_OFF, 9.9)])
    assert segment_flight(states, actions, threshold=10.0) == []


def test_a_flight_needs_one_action_per_state():
    with pytest.raises(ValueError, match="one of each per frame"):
        segment_flight(np.zeros((5, 11)), np.zeros((4, 4)), 10.0)
