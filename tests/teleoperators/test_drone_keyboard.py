"""The drone keyboard: keys to the four velocities, the flight keys, the safety pilot's control, and
its key sources (a real pseudo-terminal stands in for the pilot's terminal)."""

import os
import time

import pytest
from lerobot.teleoperators.utils import TeleopEvents, make_teleoperator_from_config

from lerobot_crash.robots.ardrone.config_ardrone import EMERGENCY, LAND, TAKEOFF
from lerobot_crash.teleoperators.drone_keyboard import DroneKeyboardTeleop, DroneKeyboardTeleopConfig
from lerobot_crash.teleoperators.drone_keyboard.key_sources import (
    KeyScriptError,
    ScriptedKeys,
    open_key_source,
    parse_key_script,
)

ZERO = {"x.vel": 0.0, "y.vel": 0.0, "z.vel": 0.0, "yaw.vel": 0.0}


@pytest.fixture
def terminal():
    """A pseudo-terminal: the teleop reads its slave side, the test types on its master side."""
    master, slave = os.openpty()
    yield master, os.ttyname(slave)
    os.close(master)
    os.close(slave)


def _teleop(terminal, **overrides) -> DroneKeyboardTeleop:
    _, path = terminal
    teleop = DroneKeyboardTeleop(DroneKeyboardTeleopConfig(key_source="terminal", tty=path, **overrides))
    teleop.connect()
    return teleop


def _type(terminal, keys: bytes, teleop):
    os.write(terminal[0], keys)
    time.sleep(0.15)  # the reader thread polls every 50 ms
    return teleop.get_action()


def test_lerobot_builds_it_from_its_config_and_its_features_are_the_four_velocities():
    teleop = make_teleoperator_from_config(DroneKeyboardTeleopConfig(key_source="script", key_script="1:t"))
    assert isinstance(teleop, DroneKeyboardTeleop)
    assert teleop.action_features == dict.fromkeys(ZERO, float) and teleop.feedback_features == {}


def test_each_key_moves_its_axis_with_its_sign(terminal):
    teleop = _teleop(terminal, speed=0.4, vertical_speed=0.3, yaw_speed=0.2, terminal_hold_s=0.1)
    try:
        expected = {b"w": ("x.vel", 0.4), b"s": ("x.vel", -0.4), b"a": ("y.vel", 0.4), b"d": ("y.vel", -0.4),
                    b"i": ("z.vel", 0.3), b"k": ("z.vel", -0.3), b"j": ("yaw.vel", 0.2), b"l": ("yaw.vel", -0.2)}
        for key, (axis, value) in expected.items():  # _type waits longer than the previous key's hold
            assert _type(terminal, key, teleop) == {**ZERO, axis: value}, key
    finally:
        teleop.disconnect()


def test_keys_combine_and_a_terminal_key_is_held_until_its_repeats_stop(terminal):
    teleop = _teleop(terminal, terminal_hold_s=0.3)
    try:
        assert _type(terminal, b"wa", teleop) == {**ZERO, "x.vel": 0.5, "y.vel": 0.5}
        assert _type(terminal, b"w", teleop)["x.vel"] == 0.5  # auto-repeat keeps it held
        time.sleep(0.4)
        assert teleop.get_action() == ZERO  # released: no repeat within terminal_hold_s
        assert _type(terminal, b"ws", teleop)["x.vel"] == 0.0  # opposite keys cancel
        assert _type(terminal, b"\x1b[A", teleop) == {**ZERO, "x.vel": 0.0, "y.vel": 0.0}  # arrows are not ours
    finally:
        teleop.disconnect()


@pytest.mark.parametrize("keys, command", [(b"t", TAKEOFF), (b"h", LAND), (b" ", EMERGENCY), (b"th ", EMERGENCY)])
def test_flight_keys_ask_once_and_emergency_wins(terminal, keys, command):
    teleop = _teleop(terminal)
    try:
        action = _type(terminal, keys, teleop)
        assert action == {**ZERO, command: 1.0}
        assert teleop.get_action() == ZERO  # asked once, not while held
    finally:
        teleop.disconnect()


def test_safety_pilot_takes_control_with_a_flight_key_and_hands_back_with_c(terminal):
    teleop = _teleop(terminal, start_in_control=False)
    try:
        assert not teleop.in_control
        assert teleop.get_teleop_events()[TeleopEvents.IS_INTERVENTION] is False
        _type(terminal, b"c", teleop)
        assert teleop.in_control
        _type(terminal, b"c", teleop)
        assert not teleop.in_control
        assert _type(terminal, b"d", teleop)["y.vel"] == -0.5 and teleop.in_control
        assert teleop.get_teleop_events()[TeleopEvents.IS_INTERVENTION] is True
        _type(terminal, b"t", teleop)
        _type(terminal, b"c", teleop)
        assert not teleop.in_control  # flight keys do not change who flies
    finally:
        teleop.disconnect()


def test_the_terminal_is_restored_on_disconnect(terminal):
    import termios

    _, path = terminal
    fd = os.open(path, os.O_RDONLY | os.O_NOCTTY)
    try:
        before = termios.tcgetattr(fd)
        teleop = _teleop(terminal)
        assert not termios.tcgetattr(fd)[3] & termios.ECHO  # no echo while flying
        teleop.disconnect()
        assert termios.tcgetattr(fd) == before
    finally:
        os.close(fd)


def test_a_key_script_plays_back_against_the_clock():
    now = [100.0]
    keys = ScriptedKeys("0.5:t, 1-2:w, 2.5:h", clock=lambda: now[0])
    keys.start()
    timeline = []
    for t in (0.0, 0.6, 1.1, 1.5, 2.1, 2.6):
        now[0] = 100.0 + t
        timeline.append(keys.events())
    assert timeline == [[], [("t", True), ("t", False)], [("w", True)], [], [("w", False)],
                        [("h", True), ("h", False)]]
    assert keys.finished


@pytest.mark.parametrize("script, message", [
    ("w", "START"), ("2-1:w", "END after START"), ("1:up", "START"), (" , ", "empty"), ("-1:w", "START")])
def test_a_bad_key_script_says_how_to_write_one(script, message):
    with pytest.raises(KeyScriptError, match=message):
        parse_key_script(script)
    with pytest.raises(KeyScriptError):
        DroneKeyboardTeleopConfig(key_source="script", key_script=script)


def test_without_display_or_terminal_the_error_says_what_to_do(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setattr("sys.stdin.isatty", lambda: False)
    with pytest.raises(ConnectionError, match="no display for pynput and stdin is not a terminal"):
        open_key_source("auto")
    with pytest.raises(ConnectionError, match="needs a display"):
        open_key_source("pynput")
    with pytest.raises(ValueError, match="needs --teleop.key_script"):
        open_key_source("script")
    with pytest.raises(ValueError, match="choose one of auto, pynput, terminal, script"):
        DroneKeyboardTeleopConfig(key_source="mouse")
