"""`lerobot-crash record`: LeRobot's own record() loop flies a virtual AR.Drone (its real wire
protocol on loopback) with Algorithm 1 as the teleop action step and the drone keyboard as the safety
pilot; the raw flight it writes labels into crash trajectories."""

from __future__ import annotations

import numpy as np
import pytest
from lerobot.datasets.lerobot_dataset import LeRobotDataset

from lerobot_crash.datasets.algorithm1 import Algorithm1Config
from lerobot_crash.datasets.features import ACTION_KEY, STATE_KEY
from lerobot_crash.datasets.label import LabelConfig, label
from lerobot_crash.datasets.labels import LabelingConfig
from lerobot_crash.datasets.record import TASK, main, with_defaults
from lerobot_crash.envs.sim import ACTION_NAMES, STATE_NAMES
from lerobot_crash.virtual_drone import VirtualDrone, VirtualDroneConfig

FPS = 10
PILOT_SPEED = 0.5  # drone_keyboard's default command while a key is held
CRUISE = Algorithm1Config().cruise


@pytest.fixture(scope="module")
def recorded(worlds, tmp_path_factory):
    """A 22 s flight: the autopilot flies; from 8 s to 10 s the pilot holds w (taking control), at
    11 s c hands control back."""
    root = tmp_path_factory.mktemp("record") / "raw"
    config = VirtualDroneConfig(world=worlds[0], at_port=0, navdata_port=0, video_port=0, control_port=0,
                                image_width=128, image_height=72, video_fps=FPS)
    with VirtualDrone(config) as drone:
        a = drone.address
        code = main([
            "--robot.type=ardrone", f"--robot.ip={a.ip}", f"--robot.at_port={a.at_port}",
            f"--robot.navdata_port={a.navdata_port}", f"--robot.video_port={a.video_port}",
            f"--robot.control_port={a.control_port}", "--robot.image_width=128", "--robot.image_height=72",
            "--teleop.type=drone_keyboard", "--teleop.key_source=script", "--teleop.key_script=8-10:w,11:c",
            "--dataset.repo_id=local/raw_flight", f"--dataset.root={root}", f"--dataset.fps={FPS}",
            "--dataset.episode_time_s=22", "--dataset.num_episodes=1", "--dataset.push_to_hub=false",
            "--dataset.no_stamp=true", "--play_sounds=false"])
        collisions = list(drone.collisions)
    return code, root, collisions


def test_the_record_loop_writes_one_raw_flight_as_lerobot_record_does(recorded):
    code, root, _ = recorded
    assert code == 0
    ds = LeRobotDataset("local/raw_flight", root=root)
    assert ds.num_episodes == 1 and ds.meta.robot_type == "ardrone" and ds.fps == FPS
    assert ds.features[STATE_KEY]["names"] == list(STATE_NAMES)
    assert ds.features[ACTION_KEY]["names"] == list(ACTION_NAMES)
    assert ds[0]["task"] == TASK


def test_the_autopilot_flies_and_the_pilot_takes_over_and_hands_back(recorded):
    _, root, collisions = recorded
    frames = LeRobotDataset("local/raw_flight", root=root).hf_dataset.to_pandas()
    actions = np.stack(frames[ACTION_KEY].to_numpy())
    # (The key script runs on the wall clock; frames come slower than 10 per second on a busy machine.)
    piloted = np.flatnonzero(actions[:, 0] == PILOT_SPEED)
    assert len(piloted) >= 5 and np.ptp(piloted) < len(piloted) + 5, "the pilot held w once, for about 2 s"
    cruising = np.flatnonzero(np.isclose(actions[:, 0], CRUISE))
    assert (cruising < piloted[0]).any(), "Algorithm 1 flew straight runs before the pilot took over"
    assert (cruising > piloted[-1]).any(), "and again after the pilot handed back"
    assert collisions, "the simulator behind the virtual drone saw no collision"


def test_the_raw_flight_labels_into_crash_trajectories(recorded, tmp_path):
    _, root, _ = recorded
    summary = label(LabelConfig(root=root, out=tmp_path / "crashes", world="test_room",
                                labeling=LabelingConfig(positive_s=0.5, negative_s=0.5)))
    assert summary["collisions"] >= 2 and summary["crashes"] >= 1
    runs = LeRobotDataset("local/crash_labeled", root=tmp_path / "crashes").hf_dataset.to_pandas()
    first_actions = np.stack(runs.groupby("episode_index")[ACTION_KEY].first().to_numpy())
    # Each trajectory is a straight run, flown by Algorithm 1 or by the pilot holding w.
    assert np.isclose(first_actions[:, :1], [CRUISE, PILOT_SPEED], atol=1e-5).any(axis=1).all()


def test_defaults_fit_a_battery_long_autopilot_flight_unless_given():
    args = with_defaults(["--dataset.episode_time_s=60", "--robot.type=ardrone", "--teleop.type=drone_keyboard"])
    assert "--dataset.episode_time_s=60" in args and "--dataset.episode_time_s=300" not in args
    assert "--teleop.start_in_control=false" in args and "--robot.takeoff_on_connect=true" in args
    assert not any("start_in_control" in a for a in with_defaults(["--teleop.type=keyboard"]))


def test_a_teleop_that_cannot_be_a_safety_pilot_is_refused(tmp_path, capsys):
    code = main(["--robot.type=ardrone", "--robot.ip=127.0.0.1", "--teleop.type=keyboard",
                 "--dataset.repo_id=local/x", f"--dataset.root={tmp_path / 'x'}", "--play_sounds=false"])
    assert code == 1
    assert "cannot be the safety pilot: use --teleop.type=drone_keyboard" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
