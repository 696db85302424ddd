"""The ardrone robot over real loopback sockets against the virtual drone: connect, take off, fly,
land; a bad link; a lost link; an exit without disconnect."""

import math
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from lerobot_crash.robots.ardrone import ARDrone, ARDroneConfig
from lerobot_crash.robots.ardrone.config_ardrone import EMERGENCY, LAND, TAKEOFF
from lerobot_crash.robots.ardrone.protocol.navdata import ControlState
from lerobot_crash.virtual_drone import VirtualDrone

STATE_KEYS = ["x.vel", "y.vel", "z.vel", "roll.pos", "pitch.pos", "yaw.pos", "z.pos",
              "x.acc", "y.acc", "z.acc", "battery.pct"]
HOVER = {"x.vel": 0.0, "y.vel": 0.0, "z.vel": 0.0, "yaw.vel": 0.0}


def fly(robot, action, seconds, fps=30):
    """Send ``action`` at ``fps`` for ``seconds``, as LeRobot's loops do; the last observation."""
    end = time.monotonic() + seconds
    obs = robot.get_observation()
    while time.monotonic() < end:
        obs = robot.get_observation()
        robot.send_action(action)
        time.sleep(1 / fps)
    return obs


def wait_until(predicate, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def test_features_are_designs_contract():
    robot = ARDrone(ARDroneConfig(image_width=320, image_height=180))
    assert list(robot.observation_features) == [*STATE_KEYS, "front"]
    assert robot.observation_features["front"] == (180, 320, 3)
    assert all(robot.observation_features[k] is float for k in STATE_KEYS)
    assert robot.action_features == {"x.vel": float, "y.vel": float, "z.vel": float, "yaw.vel": float}
    assert list(robot.cameras) == ["front"] and not robot.is_connected


@pytest.mark.parametrize("overrides, message", [
    ({"video_resolution": "1080p"}, "360p, 720p"),
    ({"camera": "rear"}, "front, bottom"),
    ({"on_link_loss": "panic"}, "land, hover"),
    ({"max_tilt_deg": 45.0}, r"max_tilt_deg=45.0: must lie in \[0.0, 30.0\]"),
    ({"image_width": 127}, "even"),
])
def test_bad_configuration_says_what_to_change(overrides, message):
    with pytest.raises(ValueError, match=message):
        ARDroneConfig(**overrides)


def test_no_drone_is_a_clear_connection_error():
    robot = ARDrone(ARDroneConfig(ip="127.0.0.1", navdata_port=9, connect_timeout_s=0.5))
    with pytest.raises(ConnectionError, match="no navdata from 127.0.0.1:9"):
        robot.connect()
    assert not robot.is_connected


def test_connects_takes_off_flies_forward_for_two_seconds_and_lands(drone, robot_config):
    robot = ARDrone(robot_config())
    robot.connect()
    try:
        assert drone.firmware.configuration["general:navdata_demo"] == "TRUE"
        assert drone.firmware.counters["ftrim"] == 1  # flat trim on connect
        obs = robot.get_observation()
        assert set(obs) == set(robot.observation_features)
        assert obs["front"].shape == (72, 128, 3) and obs["front"].dtype == np.uint8
        assert obs["z.acc"] == pytest.approx(9.81, abs=0.5) and obs["z.pos"] < 0.2 and obs["battery.pct"] == 100
        with pytest.raises(ValueError, match="missing.*yaw.vel"):
            robot.send_action({"x.vel": 0.0, "y.vel": 0.0, "z.vel": 0.0})
        with pytest.raises(ValueError, match=r"unknown \['roll.pos'\]"):
            robot.send_action({**HOVER, "roll.pos": 0.0})
        assert robot.send_action({**HOVER, "x.vel": 3.0, "yaw.vel": -7.0}) == {**HOVER, "x.vel": 1.0, "yaw.vel": -1.0}
        assert wait_until(lambda: drone.firmware.counters["pcmd_not_flying"] > 0, 1.0)  # refused on the ground

        robot.take_off()
        hover = fly(robot, HOVER, 2.0)  # the climb ends at 0.7 m/s; let it settle
        assert robot.airborne and hover["z.pos"] == pytest.approx(1.0, abs=0.12)
        start, image = drone.state().position.copy(), hover["front"]

        obs = fly(robot, {**HOVER, "x.vel": 0.8}, 2.0)
        assert obs["x.vel"] > 1.2  # forward, in REP-103
        assert obs["pitch.pos"] > math.radians(3)  # nose down is positive pitch
        assert obs["z.pos"] == pytest.approx(1.0, abs=0.15)  # the altitude holds
        assert np.abs(obs["front"].astype(int) - image.astype(int)).mean() > 3  # the view has changed
        moved = drone.state().position - start
        assert moved[0] > 1.5 and abs(moved[2]) < 0.15

        time.sleep(1.5)  # the loop stalls: no action for more than action_timeout_s
        assert abs(drone.state().velocity[0]) < 0.6  # the robot made the drone hover

        robot.land()
        assert drone.firmware.control_state == ControlState.LANDED and not drone.state().flying
    finally:
        robot.disconnect()
    assert not robot.is_connected


def test_flight_keys_in_the_action_take_off_land_and_cut_the_motors(drone, robot_config):
    robot = ARDrone(robot_config(navdata_demo=False))
    robot.connect()
    try:
        robot.send_action({**HOVER, TAKEOFF: 1.0})
        assert wait_until(lambda: robot.airborne, 5.0)
        robot.send_action({**HOVER, LAND: 1.0})
        assert wait_until(lambda: drone.firmware.control_state == ControlState.LANDED, 5.0)
        robot.send_action({**HOVER, TAKEOFF: 1.0})
        assert wait_until(lambda: robot.airborne, 5.0)
        robot.send_action({**HOVER, EMERGENCY: 1.0})
        assert wait_until(lambda: drone.firmware.emergency and not drone.state().flying, 2.0)
        assert wait_until(lambda: drone.state().altitude_m < 0.2, 3.0)  # it fell
        robot.take_off()  # clears the emergency first
        assert robot.airborne and not drone.firmware.emergency
    finally:
        robot.disconnect()
    assert not drone.state().flying


def test_keeps_flying_through_a_bad_link_and_recovers_video(drone, robot_config):
    robot = ARDrone(robot_config(navdata_demo=False))
    robot.connect()
    try:
        robot.take_off()
        drone.faults.navdata_drop_rate, drone.faults.navdata_corrupt_rate = 0.3, 0.1
        drone.faults.truncate_video_frames = 2
        fly(robot, {**HOVER, "x.vel": 0.5}, 1.0)
        drone.reset_video_connection()
        obs = fly(robot, {**HOVER, "x.vel": 0.5}, 2.5)
        client = robot._client
        assert client.navdata.receiver.dropped["bad_checksum"] > 10
        assert client.video.parser.dropped["truncated"] >= 1
        assert client.video.connections >= 2  # reconnected after the reset
        assert client.video.age_s < 0.5  # and frames flow again
        assert robot.airborne and obs["x.vel"] > 0.5 and obs["z.pos"] == pytest.approx(1.0, abs=0.2)
    finally:
        drone.faults.navdata_drop_rate = drone.faults.navdata_corrupt_rate = 0.0
        robot.disconnect()


@pytest.mark.parametrize("on_link_loss", ["land", "hover"])
def test_lost_navdata_lands_or_hovers_as_configured(drone, robot_config, on_link_loss):
    robot = ARDrone(robot_config(navdata_demo=False, link_timeout_s=0.5, on_link_loss=on_link_loss,
                                 flight_timeout_s=3.0))
    robot.connect()
    try:
        robot.take_off()
        fly(robot, {**HOVER, "x.vel": 0.3}, 0.5)
        drone.faults.navdata_blackout = True  # the drone hears the robot, the robot hears nothing
        fly(robot, {**HOVER, "x.vel": 0.3}, 2.5)  # the pilot keeps asking to fly forward
        state = drone.state()
        if on_link_loss == "land":
            assert not state.flying and state.altitude_m < 0.2
        else:
            assert state.flying and state.altitude_m == pytest.approx(1.0, abs=0.15)
            assert abs(state.velocity[0]) < 0.5  # hovering, not flying on
        drone.faults.navdata_blackout = False
        assert wait_until(lambda: robot._client.navdata.age_s < 0.1, 2.0)
    finally:
        robot.disconnect()
    assert not drone.state().flying


def test_a_cut_link_leaves_the_drone_to_its_watchdog_which_hovers(drone, robot_config):
    robot = ARDrone(robot_config(navdata_demo=False, on_link_loss="hover", flight_timeout_s=3.0))
    robot.connect()
    try:
        robot.take_off()
        fly(robot, {**HOVER, "x.vel": 0.5}, 0.5)
        drone.faults.link_cut = True
        time.sleep(2.2)  # the drone flies its last command for 2 s, then its watchdog makes it hover
        assert drone.firmware.com_watchdog and drone.state().flying
        assert wait_until(lambda: abs(drone.state().velocity[0]) < 0.5, 2.0)
        drone.faults.link_cut = False
        assert wait_until(lambda: not drone.firmware.com_watchdog, 2.0)  # the robot sent AT*COMWDG
    finally:
        robot.disconnect()
    assert not drone.state().flying


@pytest.fixture(scope="module", autouse=True)
def crashing_script(virtual_drone_config, tmp_path_factory):
    """A pilot's script that takes off and then dies of an uncaught exception, run on a virtual drone
    of its own from the start of this module (importing LeRobot takes a while): (drone, process, log)."""
    log = tmp_path_factory.mktemp("crash") / "script.log"
    with VirtualDrone(virtual_drone_config) as drone, open(log, "w") as out:
        a = drone.address
        script = textwrap.dedent(f"""
            from lerobot_crash.robots.ardrone import ARDrone, ARDroneConfig
            robot = ARDrone(ARDroneConfig(ip="{a.ip}", at_port={a.at_port}, navdata_port={a.navdata_port},
                                          video_port={a.video_port}, control_port={a.control_port},
                                          image_width=128, image_height=72, navdata_demo=False))
            robot.connect()
            robot.take_off()
            print("flying", flush=True)
            raise RuntimeError("the pilot's script crashed")
        """)
        process = subprocess.Popen([sys.executable, "-c", script], stdout=out, stderr=subprocess.STDOUT, text=True)
        try:
            yield drone, process, log
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()


def test_an_uncaught_exception_in_the_pilots_script_lands_the_drone(crashing_script):
    drone, process, log = crashing_script
    process.wait(timeout=120)
    output = log.read_text()
    assert "flying" in output and "the pilot's script crashed" in output  # it flew, then died
    assert not drone.state().flying and drone.state().altitude_m < 0.2
    assert drone.firmware.control_state == ControlState.LANDED and not drone.firmware.emergency  # landed
