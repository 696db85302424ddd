"""The virtual drone's firmware, command by command, without sockets: it must refuse what the real
AR.Drone refuses and report what it does in navdata."""

import numpy as np
import pytest

from lerobot_crash.envs.sim import SimConfig, Simulator, load_world
from lerobot_crash.robots.ardrone.protocol import at_commands as at
from lerobot_crash.robots.ardrone.protocol.navdata import (
    ControlState,
    DroneState,
    OptionTag,
    option_mask,
    parse_navdata,
)
from lerobot_crash.virtual_drone.firmware import Firmware


class Drone:
    """Firmware over a simulator, with a clock the test advances."""

    def __init__(self):
        self.sim = Simulator(load_world("hallway"), SimConfig(image_width=32, image_height=18))
        self.sim.reset(0, airborne=False)
        self.fw = Firmware(self.sim)
        self.now = 0.0
        self.seq = at.CommandSequencer()

    def send(self, *commands, sequence=None):
        if sequence is None:
            datagram = b"".join(self.seq.pack(list(commands)))
        else:
            datagram = b"".join(c.encode(sequence) for c in commands)
        self.fw.receive(datagram, self.now)

    def run(self, seconds, *commands):
        """Fly for ``seconds``, repeating ``commands`` every 30 ms as a client does."""
        for _ in range(round(seconds / 0.03)):
            if commands:
                self.send(*commands)
            self.sim.step(self.fw.action(), 0.03)
            self.now += 0.03
            self.fw.update(self.now, self.sim.state())

    def navdata(self):
        return parse_navdata(self.fw.navdata_packet(self.sim.state(), self.sim.state().accelerometer, self.now))


@pytest.fixture(scope="module")
def drone():
    return Drone()


@pytest.fixture
def fresh(drone):
    drone.sim.reset(0, airborne=False)
    drone.fw = Firmware(drone.sim)
    drone.seq = at.CommandSequencer()
    drone.now = 0.0
    return drone


def test_takes_off_hovers_and_lands_on_ref(fresh):
    fresh.run(2.0, at.ref(takeoff=True), at.hover())
    assert fresh.fw.control_state == ControlState.HOVERING
    assert fresh.sim.state().altitude_m == pytest.approx(1.0, abs=0.15)
    fresh.run(4.0, at.ref(takeoff=False), at.hover())
    assert fresh.fw.control_state == ControlState.LANDED and not fresh.sim.flying


def test_pcmd_before_take_off_is_ignored(fresh):
    start = fresh.sim.state().position.copy()
    fresh.run(1.0, at.ref(takeoff=False), at.pcmd(0.0, -1.0, 1.0, 0.0))
    assert fresh.fw.counters["pcmd_not_flying"] == round(1.0 / 0.03)
    assert np.linalg.norm(fresh.sim.state().position - start) < 0.01


def test_progressive_pcmd_flies_and_the_hover_flag_stops(fresh):
    fresh.run(2.0, at.ref(takeoff=True), at.hover())
    fresh.run(1.5, at.ref(takeoff=True), at.pcmd(0.0, -1.0, 0.0, 0.0))  # nose down: forward
    assert fresh.fw.control_state == ControlState.FLYING
    assert fresh.sim.state().velocity[0] > 1.0
    fresh.run(2.0, at.ref(takeoff=True), at.hover())
    assert fresh.fw.control_state == ControlState.HOVERING
    assert abs(fresh.sim.state().velocity[0]) < 0.4


def test_stale_sequence_numbers_are_ignored_and_one_restarts(fresh):
    fresh.send(at.ref(takeoff=False), sequence=50)
    fresh.send(at.ref(takeoff=True), sequence=49)  # lower: ignored, the drone stays landed
    fresh.send(at.ref(takeoff=True), sequence=50)  # equal: ignored too
    assert fresh.fw.counters["stale_sequence"] == 2 and fresh.fw.control_state == ControlState.LANDED
    fresh.send(at.ref(takeoff=True), sequence=1)  # a new client starts at 1
    assert fresh.fw.control_state == ControlState.TAKING_OFF


def test_emergency_toggles_on_the_rising_edge_of_the_bit(fresh):
    fresh.run(2.0, at.ref(takeoff=True), at.hover())
    fresh.run(0.3, at.ref(takeoff=True, emergency=True))  # held for 10 commands: one toggle
    assert fresh.fw.emergency and not fresh.sim.flying
    assert fresh.navdata().state & DroneState.EMERGENCY
    fresh.run(1.5, at.ref(takeoff=True))  # the fly bit does nothing in emergency: the drone falls
    assert fresh.fw.control_state == ControlState.LANDED and fresh.sim.state().altitude_m < 0.2
    fresh.run(0.3, at.ref(takeoff=False, emergency=True))  # a new rising edge resets it, on the ground
    assert not fresh.fw.emergency


def test_watchdog_hovers_after_two_silent_seconds_until_comwdg(fresh):
    fresh.run(2.0, at.ref(takeoff=True), at.hover())
    fresh.run(0.5, at.ref(takeoff=True), at.pcmd(0.0, -1.0, 0.0, 0.0))
    fresh.run(2.5)  # the link is silent
    assert fresh.fw.com_watchdog and fresh.navdata().state & DroneState.COM_WATCHDOG
    assert not fresh.fw.action().any()  # hovering
    fresh.send(at.comwdg(), sequence=1)  # the watchdog restarted the sequence count
    assert not fresh.fw.com_watchdog


def test_configuration_needs_the_sessions_ids_and_is_acknowledged(fresh):
    ids = ("0a0b0c0d", "11111111", "22222222")
    fresh.send(at.config_ids(*ids), at.config("custom:session_id", ids[0]))
    assert fresh.fw.ack and fresh.navdata().state & DroneState.COMMAND_ACK
    fresh.send(at.ctrl(at.CTRL_ACK))
    assert not fresh.fw.ack
    fresh.send(at.config("general:navdata_demo", "TRUE"))  # no AT*CONFIG_IDS: refused now
    fresh.send(at.config_ids("ffffffff", *ids[1:]), at.config("general:navdata_demo", "TRUE"))  # wrong ids
    assert fresh.fw.counters["config_refused"] == 2 and fresh.fw.bootstrap
    for key, value in (("custom:profile_id", ids[1]), ("custom:application_id", ids[2]),
                       ("general:navdata_demo", "TRUE"), ("control:euler_angle_max", "0.1")):
        fresh.send(at.config_ids(*ids), at.config(key, value))
    assert fresh.fw.configuration["general:navdata_demo"] == "TRUE" and not fresh.fw.bootstrap
    assert fresh.sim.drone.max_tilt_rad == pytest.approx(0.1)  # the simulated drone flies with it
    fresh.send(at.ctrl(at.CTRL_GET_CONFIG))
    assert fresh.fw.config_dump_requested
    assert b"control:euler_angle_max = 0.1\n" in fresh.fw.configuration_dump()


def test_navdata_bootstrap_then_demo_options_then_full(fresh):
    boot = fresh.navdata()
    assert boot.state & DroneState.NAVDATA_BOOTSTRAP and boot.demo is None
    fresh.send(at.config("general:navdata_demo", "TRUE"))
    demo_only = fresh.navdata()
    assert demo_only.demo is not None and demo_only.phys is None and demo_only.state & DroneState.NAVDATA_DEMO
    mask = option_mask(OptionTag.DEMO, OptionTag.TIME, OptionTag.PHYS_MEASURES)
    fresh.send(at.config("general:navdata_options", str(mask)))
    fresh.run(2.0, at.ref(takeoff=True), at.hover())
    n = fresh.navdata()
    assert n.demo.control_state == ControlState.HOVERING and n.state & DroneState.FLYING
    assert n.demo.altitude_mm == pytest.approx(1000, abs=150) and n.demo.battery_pct > 90
    assert n.phys.accelerometers_mg[2] == pytest.approx(-1000, abs=150)  # z down: -1 g at hover
    assert n.time_s == pytest.approx(fresh.now)
    assert fresh.fw.navdata_period_s == pytest.approx(1 / 15)
    fresh.send(at.config("general:navdata_demo", "FALSE"))
    full = fresh.navdata()
    assert full.demo is not None and full.phys is not None and not full.state & DroneState.NAVDATA_DEMO
    assert fresh.fw.navdata_period_s == pytest.approx(1 / 200)
    assert full.sequence == n.sequence + 1


def test_low_battery_refuses_take_off(fresh, monkeypatch):
    low = fresh.sim.state().__class__(**{**fresh.sim.state().__dict__, "battery_pct": 10.0})
    monkeypatch.setattr(fresh.sim, "state", lambda: low)
    fresh.send(at.ref(takeoff=True))
    assert fresh.fw.control_state == ControlState.LANDED and fresh.fw.counters["takeoff_refused_battery"] == 1
    assert fresh.fw.state_bits(low) & DroneState.LOW_BATTERY
