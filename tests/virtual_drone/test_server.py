"""The virtual drone over real loopback sockets, spoken to byte by byte (no robot in between)."""

import socket
import time

import numpy as np
import pytest

from lerobot_crash.envs.sim import SimConfig, Simulator, load_world
from lerobot_crash.robots.ardrone.protocol import at_commands as at
from lerobot_crash.robots.ardrone.protocol.navdata import NAVDATA_WAKE, DroneState, parse_navdata
from lerobot_crash.robots.ardrone.protocol.pave import FrameType, PaVEStreamParser
from lerobot_crash.robots.ardrone.protocol.video import H264Decoder
from lerobot_crash.virtual_drone import VirtualDrone, VirtualDroneConfig
from lerobot_crash.virtual_drone.cli import main

SMALL = dict(at_port=0, navdata_port=0, video_port=0, control_port=0, image_width=64, image_height=36,
             video_fps=10)


@pytest.fixture(scope="module")
def drone():
    with VirtualDrone(VirtualDroneConfig(**SMALL)) as vd:
        yield vd


def _recv_navdata(sock, predicate=lambda n: True, timeout_s=3.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        sock.settimeout(max(0.01, deadline - time.monotonic()))
        try:
            navdata = parse_navdata(sock.recvfrom(4096)[0])
        except TimeoutError:
            break
        if predicate(navdata):
            return navdata
    raise AssertionError("no such navdata")


def test_binds_loopback_ports_and_answers_a_navdata_wake(drone):
    a = drone.address
    assert a.ip == "127.0.0.1" and len({a.at_port, a.navdata_port, a.video_port, a.control_port}) >= 3
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.sendto(NAVDATA_WAKE, (a.ip, a.navdata_port))
        navdata = _recv_navdata(sock)
        assert navdata.state & DroneState.NAVDATA_BOOTSTRAP and navdata.demo is None


def test_at_commands_configure_navdata_and_the_dump_on_the_control_port(drone):
    a = drone.address
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as nav, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as cmd, \
            socket.create_connection((a.ip, a.control_port), timeout=2) as control:
        nav.sendto(NAVDATA_WAKE, (a.ip, a.navdata_port))
        _recv_navdata(nav)
        seq = at.CommandSequencer()
        for datagram in seq.pack([at.config("general:navdata_demo", "TRUE")]):
            cmd.sendto(datagram, (a.ip, a.at_port))
        acked = _recv_navdata(nav, lambda n: bool(n.state & DroneState.COMMAND_ACK))
        assert acked.demo is not None and acked.state & DroneState.NAVDATA_DEMO
        for datagram in seq.pack([at.ctrl(at.CTRL_ACK), at.ctrl(at.CTRL_GET_CONFIG)]):
            cmd.sendto(datagram, (a.ip, a.at_port))
        _recv_navdata(nav, lambda n: not n.state & DroneState.COMMAND_ACK)
        dump = control.recv(65536).decode()
        assert "general:navdata_demo = TRUE\n" in dump and "video:video_codec = 129\n" in dump


def test_video_is_pave_h264_starting_at_an_idr_of_the_rendered_camera(drone):
    a = drone.address
    parser, decoder, frames, images = PaVEStreamParser(), H264Decoder(64, 36), [], []
    with socket.create_connection((a.ip, a.video_port), timeout=2) as video:
        deadline = time.monotonic() + 5
        while len(images) < 3 and time.monotonic() < deadline:
            for frame in parser.feed(video.recv(65536)):
                frames.append(frame)
                image = decoder.decode(frame)
                if image is not None:
                    images.append(image)
    first = frames[0].header
    assert first.frame_type == FrameType.IDR and first.header1_size > 0 and first.header2_size > 0
    assert (first.display_width, first.display_height, first.encoded_width, first.encoded_height) == (64, 36, 64, 48)
    assert [f.header.frame_type for f in frames[1:3]] == [FrameType.P, FrameType.P]
    assert len(images) == 3 and images[0].shape == (36, 64, 3)
    assert decoder.dropped == {}
    # The drone stands still at its start pose: the stream shows what its camera renders there.
    camera = Simulator(load_world("hallway"), SimConfig(image_width=64, image_height=36))
    camera.reset(0, airborne=False)
    truth = camera.render().astype(int)
    camera.close()
    assert images[-1].std() > 5 and np.abs(images[-1].astype(int) - truth).mean() < 3


def test_a_port_in_use_is_a_clear_error(drone):
    config = VirtualDroneConfig(**{**SMALL, "at_port": drone.address.at_port})
    with pytest.raises(OSError, match="another one running"):
        VirtualDrone(config).start()


def test_cli_refuses_an_unknown_world(capsys):
    assert main(["--world", "no_such_world", "--at-port", "0"]) == 1
    assert "unknown world 'no_such_world'" in capsys.readouterr().out


def test_cli_refuses_odd_image_sizes(capsys):
    assert main(["--width", "65"]) == 2
    assert "even" in capsys.readouterr().out


def test_state_is_the_true_simulated_drone(drone):
    state = drone.state()
    assert not state.flying and np.allclose(state.position[:2], (2.5, 0.0), atol=0.05)
