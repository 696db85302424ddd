"""Segmentation of flights at each collision and the paper's positive/negative labels.

The paper (section III-B) finds "the exact moments of collision" in the accelerometer data, keeps
each trajectory up to its collision, and labels its first N+ frames positive (far from the
obstacle: keep going) and its last N- frames negative (close: don't), ignoring the middle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lerobot_crash.datasets.features import NEGATIVE, POSITIVE, STATE_INDEX, UNLABELED
from lerobot_crash.envs.sim import ACTION_NAMES

# A frame is part of a straight run when its command flies forward without strafing, climbing or
# turning more than a heading hold does (Algorithm 1 holds its heading with at most 0.2 of the
# yaw rate; a keyboard's forward key gives exact zeros). Fractions of the drone's maxima.
STRAIGHT_MIN_FORWARD = 0.05
STRAIGHT_MAX_SIDEWAYS = 0.05
STRAIGHT_MAX_TURN = 0.25

_ACTION = {name: i for i, name in enumerate(ACTION_NAMES)}


@dataclass(frozen=True)
class LabelingConfig:
    # N+ in seconds of flight: the first second of each run (under 1 m flown at the 1 m/s cruise,
    # accelerating from hover), so every positive frame is at least N- frames before the hit.
    positive_s: float = 1.0
    # N- in seconds: the last second before the hit, about the last metre at 1 m/s cruise; closer
    # than that the drone cannot brake (v / (g tan 12 deg) = 0.5 s) and turn away in time.
    negative_s: float = 1.0
    # Horizontal specific force (m/s^2) that means "hit": free flight reads at most drag plus tilt,
    # 0.7 1/s x 3 m/s + g tan 12 deg = 4.2 m/s^2; a hit at 0.1 m/s stopped by the hull in 10 ms reads 10.
    collision_threshold: float = 10.0

    def __post_init__(self):
        if self.positive_s <= 0 or self.negative_s <= 0:
            raise ValueError(f"positive_s and negative_s must be > 0 s, got {self.positive_s} and {self.negative_s}")
        if self.collision_threshold <= 0:
            raise ValueError(f"collision_threshold must be > 0 m/s^2, got {self.collision_threshold}")

    def n_positive(self, fps: int) -> int:
        return max(1, round(self.positive_s * fps))

    def n_negative(self, fps: int) -> int:
        return max(1, round(self.negative_s * fps))

    def info(self, fps: int, worlds: list[str]) -> dict:
        """What ``meta/info.json`` keeps with ``crash.label``: the labels can be re-derived from it."""
        return {
            "n_positive": self.n_positive(fps),
            "n_negative": self.n_negative(fps),
            "positive_s": self.positive_s,
            "negative_s": self.negative_s,
            "collision_threshold_m_s2": self.collision_threshold,
            "collision_signal": "horizontal accelerometer: hypot(x.acc, y.acc) in observation.state",
            "worlds": list(worlds),
        }


def horizontal_acceleration(states: np.ndarray) -> np.ndarray:
    """|(x.acc, y.acc)| of each observation.state row (m/s^2): what a hit jolts."""
    states = np.atleast_2d(states)
    return np.hypot(states[:, STATE_INDEX["x.acc"]], states[:, STATE_INDEX["y.acc"]])


def is_collision(state: np.ndarray, threshold: float) -> bool:
    return bool(horizontal_acceleration(state)[0] >= threshold)


def is_straight(actions: np.ndarray) -> np.ndarray:
    """Which commands (rows of ``action``) fly a straight run (see STRAIGHT_* above)."""
    a = np.atleast_2d(actions)
    return ((a[:, _ACTION["x.vel"]] >= STRAIGHT_MIN_FORWARD)
            & (np.abs(a[:, _ACTION["y.vel"]]) <= STRAIGHT_MAX_SIDEWAYS)
            & (np.abs(a[:, _ACTION["z.vel"]]) <= STRAIGHT_MAX_SIDEWAYS)
            & (np.abs(a[:, _ACTION["yaw.vel"]]) <= STRAIGHT_MAX_TURN))


def segment_flight(states: np.ndarray, actions: np.ndarray, threshold: float) -> list[tuple[int, int]]:
    """The trajectories of a raw flight, as (first frame, collision frame) index pairs.

    A collision is a frame whose accelerometer crosses ``threshold`` right after a straight command
    (the jolt shows in the observation that follows the command flown into the obstacle). Its
    trajectory is the unbroken run of straight commands before it, plus the collision frame. Hits
    while backing off, returning or turning have no straight run before them: those segments are
    dropped, as are the bounces that follow a hit.
    """
    states, actions = np.asarray(states), np.asarray(actions)
    if len(states) != len(actions):
        raise ValueError(f"{len(states)} states but {len(actions)} actions: a flight has one of each per frame")
    hit = horizontal_acceleration(states) >= threshold if len(states) else np.zeros(0, bool)
    straight = is_straight(actions) if len(actions) else np.zeros(0, bool)
    trajectories = []
    start = None  # first frame of the straight run in progress
    for k in range(len(states)):
        if hit[k]:
            if start is not None:
                trajectories.append((start, k))
            start = None
        elif straight[k]:
            start = k if start is None else start
        else:
            start = None
    return trajectories


@dataclass(frozen=True)
class Labels:
    label: np.ndarray  # int64 (L,): 1 the first N+, 0 the last N- (collision included), -1 between
    frames_to_collision: np.ndarray  # int64 (L,): L-1 ... 0
    done: np.ndarray  # bool (L,): true on the collision frame


def label_trajectory(length: int, n_positive: int, n_negative: int) -> Labels | None:
    """The paper's labels for a trajectory of ``length`` frames ending at its collision frame, or
    None when it is too short to split (fewer than N+ + N- frames)."""
    if length < n_positive + n_negative:
        return None
    label = np.full(length, UNLABELED, dtype=np.int64)
    label[:n_positive] = POSITIVE
    label[length - n_negative:] = NEGATIVE
    frames_to_collision = np.arange(length - 1, -1, -1, dtype=np.int64)
    return Labels(label, frames_to_collision, frames_to_collision == 0)

