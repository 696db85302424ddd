"""`lerobot-crash label`: raw flights, as the record loop stores them (one episode per flight, every
frame), become the crash dataset: one episode per collision, labels by N+ / N-, the raw data
untouched."""

from __future__ import annotations

import numpy as np
import pytest
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_crash.datasets.algorithm1 import Algorithm1, Phase
from lerobot_crash.datasets.features import (
    ACTION_KEY,
    DONE_KEY,
    IMAGE_KEY,
    LABEL_KEY,
    STATE_KEY,
    robot_features,
)
from lerobot_crash.datasets.label import LabelConfig, LabelError, label, main
from lerobot_crash.datasets.labels import LabelingConfig, label_trajectory
from lerobot_crash.envs.sim import DroneParams, SimConfig, Simulator

FPS = 10
RAW = "local/raw_flights_test"


@pytest.fixture(scope="module")
def raw_flights(room, tmp_path_factory):
    """Two flights of Algorithm 1 in the test room, every frame recorded; and each one's crash count."""
    root = tmp_path_factory.mktemp("raw") / "flights"
    ds = LeRobotDataset.create(RAW, FPS, robot_features(18, 32), root=root, robot_type="ardrone")
    crashes = []
    for seed in (4, 5):
        sim = Simulator(room, SimConfig(seed=seed, image_width=32, image_height=18), DroneParams(battery_life_s=50))
        sim.reset(seed % 5, airborne=False)
        sim.take_off()
        alg = Algorithm1(seed=seed)
        state = sim.observation_state()
        while True:
            action, phase = alg.step(state, 1 / FPS)
            ds.add_frame({IMAGE_KEY: sim.render(), STATE_KEY: state, ACTION_KEY: action, "task": "Algorithm 1"})
            if phase is Phase.DONE:
                break
            sim.step(action, 1 / FPS)
            state = sim.observation_state()
        ds.save_episode()
        crashes.append(alg.crashes)
        sim.close()
    ds.finalize()
    return root, crashes


def test_a_flight_with_k_collisions_gives_k_trajectories(raw_flights, tmp_path, tree_digest):
    root, crashes = raw_flights
    before = tree_digest(root)
    summary = label(LabelConfig(root=root, out=tmp_path / "crashes", world="test_room"))
    assert summary["flights"] == 2
    assert summary["collisions"] == sum(crashes) >= 4
    assert summary["crashes"] + summary["too_short_dropped"] == sum(crashes)
    assert summary["crashes"] >= 2
    assert tree_digest(root) == before, "the raw dataset was modified"


def test_the_labelled_trajectories_follow_n_plus_and_n_minus(raw_flights, tmp_path):
    root, _ = raw_flights
    out = tmp_path / "crashes"
    label(LabelConfig(root=root, out=out, out_repo_id="local/labelled", world="test_room",
                      labeling=LabelingConfig(positive_s=0.5, negative_s=0.8)))
    ds = LeRobotDataset("local/labelled", root=out)
    info = ds.meta.features[LABEL_KEY]["info"]
    assert (info["n_positive"], info["n_negative"], info["worlds"]) == (5, 8, ["test_room"])
    frames = ds.hf_dataset.to_pandas()
    for _, episode in frames.groupby("episode_index"):
        assert episode[LABEL_KEY].tolist() == label_trajectory(len(episode), 5, 8).label.tolist()
        assert episode[DONE_KEY].tolist()[-1] and not any(episode[DONE_KEY].tolist()[:-1])
        last = episode[STATE_KEY].iloc[-1]
        assert np.hypot(last[7], last[8]) >= 10.0
    item = ds[0]
    assert item[IMAGE_KEY].shape == (3, 18, 32) and item[IMAGE_KEY].std() > 0.01
    card = (out / "README.md").read_text()
    assert "| N+ | 5 frames (0.5 s)" in card and "test_room" in card


def test_the_images_are_the_flight_s_own_frames(raw_flights, tmp_path):
    root, _ = raw_flights
    out = tmp_path / "crashes"
    label(LabelConfig(root=root, out=out, out_repo_id="local/labelled"))
    raw, crash = LeRobotDataset(RAW, root=root), LeRobotDataset("local/labelled", root=out)
    # Find the labelled collision frame in the raw flight by its state, and compare the pictures.
    raw_states = np.stack(raw.hf_dataset.to_pandas()[STATE_KEY].to_numpy())
    last = len(crash) - 1
    match = np.flatnonzero(np.all(raw_states == crash[last][STATE_KEY].numpy(), axis=1))
    assert len(match) == 1
    difference = (raw[int(match[0])][IMAGE_KEY] - crash[last][IMAGE_KEY]).abs().mean()
    assert difference < 0.05, "the crash dataset's frame is not the raw flight's"


def test_bad_input_is_refused_and_nothing_is_written(raw_flights, tmp_path, capsys):
    root, _ = raw_flights
    with pytest.raises(LabelError, match="inside the raw dataset"):
        label(LabelConfig(root=root, out=root / "crashes"))
    with pytest.raises(LabelError, match="not a LeRobot dataset"):
        label(LabelConfig(root=tmp_path, out=tmp_path / "out"))
    (tmp_path / "taken").mkdir()
    assert main([f"--root={root}", f"--out={tmp_path / 'taken'}"]) == 1
    assert "already exists" in capsys.readouterr().err
    assert not (root / "crashes").exists() and not (tmp_path / "out").exists()


def test_a_recording_of_another_robot_is_refused(tmp_path):
    features = {"observation.state": {"dtype": "float32", "shape": (2,), "names": ["shoulder.pos", "elbow.pos"]},
                "action": {"dtype": "float32", "shape": (2,), "names": ["shoulder.pos", "elbow.pos"]}}
    ds = LeRobotDataset.create("local/arm", FPS, features, root=tmp_path / "arm")
    ds.add_frame({"observation.state": np.zeros(2, np.float32), "action": np.zeros(2, np.float32), "task": "t"})
    ds.save_episode()
    ds.finalize()
    with pytest.raises(LabelError, match="must have the AR.Drone's names"):
        label(LabelConfig(root=tmp_path / "arm", out=tmp_path / "out"))


def test_raw_flights_on_an_unreachable_hub_are_a_clear_error(tmp_path, monkeypatch):
    from huggingface_hub import constants

    monkeypatch.setattr(constants, "HF_HUB_OFFLINE", True)
    with pytest.raises(LabelError, match="cannot read the raw flights someone/raw_flights: OfflineModeIsEnabled"):
        label(LabelConfig(repo_id="someone/raw_flights", out=tmp_path / "crashes"))
    assert not (tmp_path / "crashes").exists()
