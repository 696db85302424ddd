"""LeRobot's own CLIs, as a user runs them, fly the virtual drone: ``lerobot-teleoperate`` with keys
typed into its terminal, ``lerobot-record`` with the drone keyboard playing a key script (LeRobot's
recording keys would read the same terminal); the dataset reads back with ``LeRobotDataset``."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from lerobot.datasets import LeRobotDataset

from lerobot_crash.robots.ardrone.protocol.navdata import ControlState
from lerobot_crash.virtual_drone import VirtualDrone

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


def test_lerobot_teleoperate_flies_the_virtual_drone_from_keys_typed_in_its_terminal(drone):
    """The pilot's terminal is a pseudo-terminal: the test types t, holds w (as a terminal repeats a
    held key), then presses Ctrl-C mid-flight; LeRobot's loop ends and the robot lands the drone."""
    master, slave = os.openpty()
    pilot = subprocess.Popen([str(BIN / "lerobot-teleoperate"), *robot_args(drone), "--teleop.type=drone_keyboard",
                              "--fps=30"], stdin=slave, stdout=slave, stderr=slave, start_new_session=True)
    os.close(slave)
    output = bytearray()
    reader = threading.Thread(target=_drain, args=(master, output), daemon=True)
    reader.start()
    track = Track(drone)
    start_x = drone.state().position[0]
    try:
        assert _until(lambda: b"ARDrone connected" in output or pilot.poll() is not None, 180)
        assert _until(lambda: _type_until(master, b"t", lambda: drone.state().altitude_m > 0.8), 20)
        assert _until(lambda: _type_until(master, b"w", lambda: drone.state().position[0] - start_x > 1.5), 20)
        assert drone.state().flying
        pilot.send_signal(signal.SIGINT)  # what the terminal sends on Ctrl-C
        pilot.wait(timeout=60)
    finally:
        if pilot.poll() is None:
            pilot.kill()
        os.close(master)
    states = track.stop()
    assert pilot.returncode == 0, bytes(output[-3000:]).decode(errors="replace")
    assert not states[-1].flying and drone.firmware.control_state == ControlState.LANDED  # landed, not dropped
    assert not drone.firmware.emergency


def _drain(fd: int, into: bytearray) -> None:
    """Keep reading the pilot's terminal, as a terminal window does (LeRobot prints every loop)."""
    while True:
        try:
            data = os.read(fd, 4096)
        except OSError:
            return
        if not data:
            return
        into += data


def _type_until(fd: int, key: bytes, done) -> bool:
    """Type ``key`` 20 times a second (a held key's auto-repeat) for up to 0.5 s, until ``done()``."""
    for _ in range(10):
        if done():
            return True
        os.write(fd, key)
        time.sleep(0.05)
    return done()


def _until(predicate, timeout_s: float) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


@pytest.fixture(scope="module", autouse=True)
def recording(virtual_drone_config, tmp_path_factory):
    """``lerobot-record`` flying a second virtual drone, started with this module so that it imports
    LeRobot (tens of seconds on a busy machine) while the teleoperate test flies:
    (its virtual drone, the process, the dataset root, the process's log)."""
    root = tmp_path_factory.mktemp("record") / "ardrone_flight"
    log = root.parent / "lerobot-record.log"
    with VirtualDrone(virtual_drone_config) as drone, open(log, "w") as out:
        process = subprocess.Popen(
            [str(BIN / "lerobot-record"), *robot_args(drone), "--robot.takeoff_on_connect=true",
             "--teleop.type=drone_keyboard", "--teleop.key_source=script", "--teleop.key_script=1-3:w",
             "--dataset.repo_id=local/ardrone_flight", f"--dataset.root={root}",
             "--dataset.single_task=fly forward", "--dataset.fps=10", "--dataset.episode_time_s=4",
             "--dataset.num_episodes=1", "--dataset.push_to_hub=false", "--dataset.no_stamp=true",
             "--play_sounds=false"], stdout=out, stderr=subprocess.STDOUT)
        try:
            yield drone, process, root, log
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()


def test_lerobot_record_writes_a_dataset_of_a_flight_that_reads_back(recording):
    drone, process, root, log = recording
    assert process.wait(timeout=240) == 0, log.read_text()[-3000:]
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
