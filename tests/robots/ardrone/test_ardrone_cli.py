"""LeRobot's own CLIs, as a user runs them, fly the virtual drone: ``lerobot-teleoperate`` and
``lerobot-record`` (in a subprocess, registered through the plugin), with the drone keyboard playing
a key script since no one types here; the recorded dataset reads back with ``LeRobotDataset``."""

import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
from lerobot.datasets import LeRobotDataset

from lerobot_crash.robots.ardrone.protocol.navdata import ControlState

BIN = Path(sys.executable).parent
STATE_KEYS = ["x.vel", "y.vel", "z.vel", "roll.pos", "pitch.pos", "yaw.pos", "z.pos",
              "x.acc", "y.acc", "z.acc", "battery.pct"]


def robot_args(drone) -> list[str]:
    a = drone.address
    return ["--robot.type=ardrone", f"--robot.ip={a.ip}", f"--robot.at_port={a.at_port}",
            f"--robot.navdata_port={a.navdata_port}", f"--robot.video_port={a.video_port}",
            f"--robot.control_port={a.control_port}", "--robot.image_width=128", "--robot.image_height=72"]


class Track(threading.Thread):
    """The drone's true states, sampled while a CLI flies it."""

    def __init__(self, drone):
        super().__init__(daemon=True)
        self.drone, self.states, self.running = drone, [], True
        self.start()

    def run(self):
        while self.running:
            self.states.append(self.drone.state())
            time.sleep(0.05)

    def stop(self):
        self.running = False
        self.join()
        return self.states


def run(command: list[str]) -> subprocess.CompletedProcess:
    result = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr[-3000:]
    return result


def test_lerobot_teleoperate_flies_the_virtual_drone_and_ctrl_c_lands_it(drone):
    track = Track(drone)
    start_x = drone.state().position[0]
    pilot = subprocess.Popen(
        [str(BIN / "lerobot-teleoperate"), *robot_args(drone), "--teleop.type=drone_keyboard",
         "--teleop.key_source=script", "--teleop.key_script=0.2:t, 1.5-3.5:w", "--fps=30"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline and pilot.poll() is None and \
                drone.state().position[0] - start_x < 1.5:  # t took off, w flies forward
            time.sleep(0.1)
        assert pilot.poll() is None and drone.state().flying
        pilot.send_signal(signal.SIGINT)  # the user's Ctrl-C, mid-flight
        _, stderr = pilot.communicate(timeout=60)
    finally:
        if pilot.poll() is None:
            pilot.kill()
    states = track.stop()
    assert pilot.returncode == 0, stderr[-3000:]
    assert max(s.altitude_m for s in states) > 0.8
    assert not states[-1].flying and drone.firmware.control_state == ControlState.LANDED  # landed, not dropped
    assert not drone.firmware.emergency


def test_lerobot_record_writes_a_dataset_of_a_flight_that_reads_back(drone, tmp_path):
    root = tmp_path / "ardrone_flight"
    run([str(BIN / "lerobot-record"), *robot_args(drone), "--robot.takeoff_on_connect=true",
         "--teleop.type=drone_keyboard", "--teleop.key_source=script", "--teleop.key_script=1-3:w",
         "--dataset.repo_id=local/ardrone_flight", f"--dataset.root={root}", "--dataset.single_task=fly forward",
         "--dataset.fps=10", "--dataset.episode_time_s=4", "--dataset.num_episodes=1",
         "--dataset.push_to_hub=false", "--dataset.no_stamp=true", "--play_sounds=false"])
    assert not drone.state().flying  # landed when recording ended

    dataset = LeRobotDataset("local/ardrone_flight", root=root)
    assert dataset.meta.robot_type == "ardrone" and dataset.num_episodes == 1
    assert 30 <= dataset.num_frames <= 40
    assert dataset.features["observation.state"]["names"] == STATE_KEYS
    assert dataset.features["action"]["names"] == ["x.vel", "y.vel", "z.vel", "yaw.vel"]
    assert dataset.features["observation.images.front"]["shape"] == (72, 128, 3)

    frames = [dataset[i] for i in range(dataset.num_frames)]
    actions = np.stack([f["action"].numpy() for f in frames])
    states = np.stack([f["observation.state"].numpy() for f in frames])
    forward = actions[:, 0] == 0.5
    assert 15 <= forward.sum() <= 21 and not actions[~forward].any()  # w held 2 s of the 4, nothing else
    assert states[forward, 0].max() > 0.8  # the drone sped up
    assert np.abs(states[:, 6] - 1.0).max() < 0.25  # in the air all along, at the flight height
    first, last = frames[0]["observation.images.front"], frames[-1]["observation.images.front"]
    assert first.shape == (3, 72, 128) and (first - last).abs().mean() > 0.01  # the view changed
    assert frames[0]["task"] == "fly forward"
