"""Algorithm 1 against the simulator: it flies straight into things, the simulator confirms every
hit it reports, it comes back to where it started, and the flight's own record (what lerobot-record
would store) segments into exactly the trajectories it flew."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from lerobot_crash.datasets.algorithm1 import Algorithm1, Algorithm1Config, Phase
from lerobot_crash.datasets.collect import fly
from lerobot_crash.datasets.labels import LabelingConfig, horizontal_acceleration, is_straight, segment_flight
from lerobot_crash.datasets.localizer import DeadReckoning, ExternalPose
from lerobot_crash.envs.sim import DroneParams, SimConfig, Simulator

FPS = 10
IMAGE = {"image_width": 32, "image_height": 18}
THRESHOLD = LabelingConfig().collision_threshold


@dataclass
class Frame:
    state: np.ndarray
    action: np.ndarray
    phase: Phase
    contact: object  # the simulator's contact during the step that led to this frame, if any
    position: np.ndarray  # true position
    restarts: int  # returns given up so far (the start moved to where the drone was)


def simulator(plan, battery_s=90.0, seed=0):
    sim = Simulator(plan, SimConfig(seed=seed, **IMAGE), DroneParams(battery_life_s=battery_s))
    sim.reset(0, airborne=False)
    sim.take_off()
    return sim


def raw_flight(sim, alg) -> list[Frame]:
    """Every frame of one flight, as a recording of the whole flight has it."""
    frames, state, contact = [], sim.observation_state(), None
    while True:
        action, phase = alg.step(state, 1 / FPS)
        frames.append(Frame(state, action, phase, contact, sim.state().position.copy(), alg.restarts))
        if phase is Phase.DONE:
            return frames
        info = sim.step(action, 1 / FPS)
        state, contact = sim.observation_state(), info.collision


def motion_capture(sim):
    return ExternalPose(lambda: (*sim.state().position[:2], sim.state().yaw))


@pytest.fixture(scope="module")
def flight(room):
    sim = simulator(room)
    alg = Algorithm1(seed=3)
    frames = raw_flight(sim, alg)
    sim.close()
    return alg, frames


def test_every_recorded_trajectory_ends_at_a_collision_the_simulator_confirms(room):
    sim = simulator(room, seed=1)
    alg = Algorithm1(seed=1)
    trajectories = list(fly(sim, alg, FPS, "test_room"))
    assert len(trajectories) >= 4 and len(trajectories) == alg.crashes
    for t in trajectories:
        assert t.surface in ("wall", "glass", "chair", "frame"), "the simulator saw no contact for this hit"
        jolts = horizontal_acceleration(t.states)
        assert jolts[-1] >= THRESHOLD and (jolts[:-1] < THRESHOLD).all(), "the hit is the last frame, and only it"
        assert is_straight(t.actions[:-1]).all(), "a trajectory is one straight run"
        assert t.images.shape == (len(t), 18, 32, 3) and t.distance_m > 0


def test_the_flight_record_segments_into_exactly_the_trajectories_flown(flight):
    alg, frames = flight
    flown, start = [], None
    for k, f in enumerate(frames):
        if f.phase is Phase.STRAIGHT and start is None:
            start = k
        elif f.phase is Phase.COLLIDED:
            flown.append((start, k))
            start = None
        elif f.phase is not Phase.STRAIGHT:
            start = None
    states = np.array([f.state for f in frames])
    actions = np.array([f.action for f in frames])
    assert len(flown) == alg.crashes >= 4
    assert segment_flight(states, actions, THRESHOLD) == flown


def test_turning_picks_a_new_random_direction_each_time(flight):
    _, frames = flight
    headings = [f.state[5] for f, g in zip(frames, frames[1:]) if f.phase is Phase.TURN and g.phase is Phase.STRAIGHT]
    assert len(headings) >= 4 and np.ptp(headings) > math.radians(60)


@pytest.mark.parametrize("localizer, tolerance_m", [
    ("motion_capture", Algorithm1Config().position_tolerance_m + 0.1),  # a true pose: Algorithm 1's epsilon
    ("dead_reckoning", 1.0),  # the drone's drifting odometry: within a metre after the first crashes
])
def test_the_return_brings_the_drone_back_near_the_start(room, localizer, tolerance_m):
    sim = simulator(room, battery_s=60.0, seed=3)
    alg = Algorithm1(localizer=motion_capture(sim) if localizer == "motion_capture" else DeadReckoning(), seed=3)
    frames = raw_flight(sim, alg)
    take_off = next(f.position for f in frames if f.phase is Phase.TURN)
    # Arrivals back at the take-off point, before any blocked return moved the start elsewhere.
    arrivals = [g.position for f, g in zip(frames, frames[1:])
                if f.phase is Phase.RETURN and g.phase is Phase.TURN and g.restarts == 0]
    assert len(arrivals) >= 3, "the drone did not come back after its crashes"
    errors = [float(np.linalg.norm(a[:2] - take_off[:2])) for a in arrivals[:3]]
    assert max(errors) < tolerance_m, errors


def test_a_drone_that_cannot_recover_ends_the_flight(room):
    sim = simulator(room)
    alg = Algorithm1(seed=0)
    state = sim.observation_state()
    for _ in range(50):
        action, phase = alg.step(state, 1 / FPS)
        sim.step(action, 1 / FPS)
        state = sim.observation_state()
    assert phase is not Phase.DONE
    sim.emergency()  # motors off: it falls to the floor
    for _ in range(20):
        action, phase = alg.step(state, 1 / FPS)
        sim.step(action, 1 / FPS)
        state = sim.observation_state()
    assert phase is Phase.DONE and not action.any()


def test_a_run_with_nothing_in_the_way_is_abandoned_not_recorded(room):
    sim = simulator(room, battery_s=20.0)
    alg = Algorithm1(Algorithm1Config(max_straight_s=0.5), seed=0)
    assert list(fly(sim, alg, FPS, "test_room")) == []
    assert alg.abandoned_runs > 0 and alg.crashes == 0
