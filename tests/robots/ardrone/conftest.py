"""A virtual AR.Drone on free loopback ports, and robot configurations that fly it."""

import pytest

from lerobot_crash.robots.ardrone import ARDroneConfig
from lerobot_crash.virtual_drone import VirtualDrone, VirtualDroneConfig

# Small and slow video so that the tests leave the two cores to the rest of the suite.
WIDTH, HEIGHT, FPS = 128, 72, 10


@pytest.fixture(scope="module")
def virtual_drone_config() -> VirtualDroneConfig:
    # The NSH entrance: 25 m ahead and 2 m either side of start pose 0, room for a few seconds' flight.
    return VirtualDroneConfig(world="nsh_entrance", at_port=0, navdata_port=0, video_port=0, control_port=0,
                              image_width=WIDTH, image_height=HEIGHT, video_fps=FPS)


@pytest.fixture(scope="module")
def virtual_drone(virtual_drone_config):
    with VirtualDrone(virtual_drone_config) as drone:
        yield drone


@pytest.fixture
def drone(virtual_drone):
    """The virtual drone, landed at its start pose, with a perfect link."""
    virtual_drone.reset()
    faults = virtual_drone.faults
    faults.navdata_drop_rate = faults.navdata_corrupt_rate = 0.0
    faults.navdata_blackout = faults.link_cut = False
    return virtual_drone


@pytest.fixture
def robot_config(drone):
    """``robot_config(**overrides)``: an ARDroneConfig for the virtual drone's ports."""
    a = drone.address

    def make(**overrides) -> ARDroneConfig:
        values = dict(ip=a.ip, at_port=a.at_port, navdata_port=a.navdata_port, video_port=a.video_port,
                      control_port=a.control_port, image_width=WIDTH, image_height=HEIGHT)
        return ARDroneConfig(**{**values, **overrides})

    return make
