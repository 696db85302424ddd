"""The simulated AR.Drone: it flies like the real one, hits what the floor plan puts in its way, and
its sensors tell when it did."""

import dataclasses
import math

import numpy as np
import pytest

from lerobot_crash.envs.sim import (
    STATE_NAMES,
    DroneParams,
    SensorNoise,
    SimConfig,
    Simulator,
    load_world,
    world_names,
)
from lerobot_crash.envs.sim.floorplan import StartPose

PERFECT_SENSORS = SensorNoise(accelerometer_std=0, accelerometer_bias_std=0, velocity_std=0, velocity_scale_std=0,
                              velocity_bias_std=0, gyro_bias_std=0, yaw_drift_walk=0)
FORWARD = [0.3, 0, 0, 0]


def fly_until_collision(sim, action, max_s=60.0, dt=0.1):
    for _ in range(int(max_s / dt)):
        info = sim.step(action, dt)
        if info.collision:
            return info
    raise AssertionError("no collision")


@pytest.mark.parametrize("name", world_names())
def test_every_world_loads_and_renders(name):
    sim = Simulator(load_world(name), SimConfig(image_width=64, image_height=36))
    for pose in range(5):
        sim.reset(pose)
        image = sim.render()
        assert image.shape == (36, 64, 3) and image.dtype == np.uint8
        assert image.std() > 0.5, "the camera sees one flat colour"
        assert sim.step([0, 0, 0, 0], 0.5).collision is None, "the start pose is inside something"
    sim.close()


def test_the_camera_renders_640x360():
    sim = Simulator(load_world("hallway"), SimConfig(image_width=640, image_height=360))
    assert sim.render().shape == (360, 640, 3)
    sim.close()


@pytest.mark.parametrize("world, pose", [("hallway", 0), ("hallway", 3), ("wean_hall", 0), ("nsh_4th_floor", 1)])
def test_flying_straight_hits_the_wall_at_the_distance_the_geometry_predicts(world, pose):
    plan = load_world(world)
    sim = Simulator(plan, SimConfig(noise=PERFECT_SENSORS))
    start = plan.start_poses[pose]
    predicted, surface = sim.ray_distance(start.at, math.radians(start.yaw))
    sim.reset(pose)
    info = fly_until_collision(sim, FORWARD)
    flown = math.dist(start.at, info.collision.position[:2])
    half_hull = DroneParams().hull_size_m[0] / 2
    assert info.collision.surface == surface
    assert predicted - 2 * half_hull < flown < predicted, (flown, predicted)


def test_glass_stops_the_drone_but_the_camera_sees_through_it():
    plan = load_world("glass_door")
    sim = Simulator(plan, SimConfig(noise=PERFECT_SENSORS))
    sim.reset(0)
    assert fly_until_collision(sim, FORWARD).collision.surface == "glass"

    near_the_door = StartPose(at=(14.5, 0.0), yaw=0.0)

    def view(p):
        s = Simulator(p, SimConfig(image_width=128, image_height=72))
        s.reset(near_the_door)
        image = s.render().astype(float)
        s.close()
        return image

    with_glass = view(plan)
    without_glass = view(dataclasses.replace(plan, glass=()))
    pane = plan.glass[0]
    opaque = dataclasses.replace(plan, glass=(), walls=plan.walls + (dataclasses.replace(plan.walls[0], points=pane.points),))
    with_wall = view(opaque)
    seen_through = np.abs(with_glass - without_glass).mean()
    blocked = np.abs(with_wall - without_glass).mean()
    assert seen_through < blocked / 4, (seen_through, blocked)


def test_the_accelerometer_at_impact_stands_far_above_its_free_flight_level():
    sim = Simulator(load_world("hallway"))
    sim.reset(0)
    gravity = np.array([0, 0, 9.81])
    free_flight = []
    for _ in range(600):
        info = sim.step([0.4, 0, 0, 0], 0.1)
        if info.collision:
            break
        free_flight.append(np.linalg.norm(sim.state().accelerometer - gravity))
    assert info.collision is not None
    impact = np.linalg.norm(sim.state().accelerometer - gravity)
    assert max(free_flight) < 3.0
    assert impact > 5 * max(free_flight), (impact, max(free_flight))


def test_at_rest_the_accelerometer_reads_gravity_up():
    sim = Simulator(load_world("hallway"))
    sim.reset(0, airborne=False)
    sim.step([0, 0, 0, 0], 0.5)  # settle on the floor
    sim.step([0, 0, 0, 0], 0.1)
    assert sim.state().accelerometer == pytest.approx([0, 0, 9.81], abs=0.5)


def test_zero_command_hovers_at_the_flying_height():
    sim = Simulator(load_world("hallway"))
    sim.reset(2)
    for _ in range(50):
        sim.step([0, 0, 0, 0], 0.1)
    s = sim.state()
    assert s.altitude_m == pytest.approx(1.0, abs=0.05)
    assert math.dist(s.position[:2], load_world("hallway").start_poses[2].at) < 0.5
    assert np.linalg.norm(s.velocity) < 0.15


def test_commands_follow_the_axes_and_the_tilt_limit():
    sim = Simulator(load_world("nsh_entrance"), SimConfig(noise=PERFECT_SENSORS))
    max_tilt = DroneParams().max_tilt_rad
    for action, axis, sign in (([1, 0, 0, 0], 0, +1), ([0, 1, 0, 0], 1, +1), ([0, -1, 0, 0], 1, -1)):
        sim.reset(0)
        tilts = []
        for _ in range(15):
            sim.step(action, 0.1)
            s = sim.state()
            tilts.append(max(abs(s.roll), abs(s.pitch)))
        assert sign * s.velocity[axis] > 1.0, (action, s.velocity)
        assert max(tilts) < max_tilt * 1.15
    sim.reset(0)
    for _ in range(10):
        sim.step([0, 0, 1, 0], 0.1)
    assert sim.state().altitude_m == pytest.approx(1.0 + 0.7 * 1.0, abs=0.15)  # 0.7 m/s for 1 s
    sim.reset(0)
    sim.step([0, 0, 0, 0.5], 1.0)
    yaw_before = sim.state().yaw
    sim.step([0, 0, 0, 0.5], 1.0)
    turned = math.remainder(sim.state().yaw - yaw_before, 2 * math.pi)
    assert turned == pytest.approx(math.radians(50), abs=math.radians(5))  # half of 100 deg/s, to the left


def test_the_velocity_estimate_drifts_but_tracks():
    sim = Simulator(load_world("hallway"))
    sim.reset(0)
    errors = []
    for _ in range(100):
        sim.step(FORWARD, 0.1)
        s = sim.state()
        errors.append(np.linalg.norm(s.velocity_estimate - s.velocity))
    assert 0.0 < np.mean(errors) < 0.2


def test_same_seed_same_flight_other_seed_other_flight():
    def flight(seed):
        sim = Simulator(load_world("hallway_with_chairs"), SimConfig(image_width=64, image_height=36, seed=seed))
        sim.reset(0)
        frames, states = [], []
        for k in range(20):
            sim.step([0.3, 0.1 * math.sin(k), 0, 0.2], 0.1)
            frames.append(sim.render())
            states.append(sim.observation_state())
        sim.close()
        return np.stack(frames), np.stack(states)

    a, b, c = flight(0), flight(0), flight(1)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[1], c[1])


def test_observation_state_is_the_contract():
    sim = Simulator(load_world("hallway"))
    sim.reset(0)
    state = sim.observation_state()
    assert state.shape == (len(STATE_NAMES),) == (11,) and state.dtype == np.float32
    assert state[STATE_NAMES.index("z.pos")] == pytest.approx(1.0, abs=0.05)
    assert state[STATE_NAMES.index("battery.pct")] == pytest.approx(100, abs=0.1)


def test_take_off_climbs_gently_and_a_long_wait_on_the_ground_does_not_make_it_drift():
    sim = Simulator(load_world("nsh_entrance"))
    sim.reset(0, airborne=False)
    sim.step([0, 0, 0, 0], 120.0)  # two minutes on the floor before take-off
    sim.take_off()
    gravity = np.array([0, 0, 9.81])
    peak = 0.0
    for _ in range(40):
        sim.step([0, 0, 0, 0], 0.1)
        peak = max(peak, np.linalg.norm(sim.state().accelerometer - gravity))
    assert sim.state().altitude_m == pytest.approx(1.0, abs=0.05)
    assert peak < 5.0, "a take-off must not look like a collision to the accelerometer"
    assert np.linalg.norm(sim.state().velocity) < 0.2


def test_cutting_the_motors_drops_the_drone_and_landing_stops_them():
    sim = Simulator(load_world("hallway"))
    sim.reset(0)
    sim.land()
    for _ in range(40):
        sim.step([0, 0, 0, 0], 0.1)
    assert not sim.flying and sim.state().altitude_m < 0.1
    sim.take_off()
    for _ in range(40):
        sim.step([0, 0, 0, 0], 0.1)
    assert sim.flying and sim.state().altitude_m == pytest.approx(1.0, abs=0.05)
    sim.emergency()
    sim.step([0, 0, 0, 0], 1.0)
    assert not sim.flying and sim.state().altitude_m < 0.1


def test_a_hit_that_knocks_the_drone_over_cannot_be_recovered():
    sim = Simulator(load_world("hallway"))
    sim.reset(0)
    sim.data.qvel[sim._qvel + 3] = 40.0  # a hard knock: spinning about the roll axis
    sim.step([0, 0, 0, 0], 1.0)
    assert sim.cannot_recover and not sim.flying


@pytest.mark.parametrize("gap_m", [0.3, 0.1])
def test_a_wall_just_in_front_of_the_camera_is_seen_not_clipped_away(gap_m):
    plan = load_world("hallway")  # 30 m long: MuJoCo's own clip planes scale with that
    sim = Simulator(plan, SimConfig(image_width=64, image_height=36))
    nose = DroneParams().hull_size_m[0] / 2
    wall_face = 30 - 0.075
    sim.reset(StartPose(at=(wall_face - nose - gap_m, 0.0), yaw=0.0))
    image = sim.render()
    depth = sim.render_depth()
    assert image.mean() > 20, "the wall came out black"
    assert np.median(depth) == pytest.approx(gap_m + 0.01, abs=0.05)
    sim.close()
