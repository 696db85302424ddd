"""AR.Drone link numbers on the virtual drone: command-to-navdata latency and H.264 decode rate.

    .venv/bin/python benchmarks/bench_ardrone.py

- latency, protocol: an AT*CONFIG datagram sent -> the first navdata packet with the ACK bit, in demo
  navdata (15 Hz) and full navdata (200 Hz): what any command waits to be seen acknowledged.
- latency, robot: ``send_action(x.vel=1)`` -> navdata first shows the nose down by 1 degree (the 30 ms
  command tick, the firmware, the simulated attitude loop, the navdata period).
- decode: PaVE parsing + H.264 decoding + RGB conversion of a 640x360 stream of the simulated camera,
  alone (frames/s one core can decode) and end to end (the virtual drone rendering, encoding and
  streaming 30 frames/s to the robot, on this machine).
"""

from __future__ import annotations

import argparse
import math
import random
import socket
import statistics
import time

from lerobot_crash.envs.sim import SimConfig, Simulator, load_world
from lerobot_crash.robots.ardrone import ARDrone, ARDroneConfig
from lerobot_crash.robots.ardrone.protocol import at_commands as at
from lerobot_crash.robots.ardrone.protocol.navdata import NAVDATA_WAKE, DroneState, parse_navdata
from lerobot_crash.robots.ardrone.protocol.pave import PaVEStreamParser
from lerobot_crash.robots.ardrone.protocol.video import H264Decoder
from lerobot_crash.virtual_drone import VirtualDrone, VirtualDroneConfig
from lerobot_crash.virtual_drone.camera import H264Encoder

FREE_PORTS = dict(at_port=0, navdata_port=0, video_port=0, control_port=0)


def _summary(samples_s: list[float]) -> str:
    ms = sorted(1000 * s for s in samples_s)
    return (f"median {statistics.median(ms):6.1f} ms   p95 {ms[int(0.95 * (len(ms) - 1))]:6.1f} ms   "
            f"max {ms[-1]:6.1f} ms   (n={len(ms)})")


def protocol_latency(drone: VirtualDrone, demo: bool, repeats: int) -> list[float]:
    a = drone.address
    samples = []
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as nav, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as cmd:
        nav.settimeout(2.0)
        nav.sendto(NAVDATA_WAKE, (a.ip, a.navdata_port))
        seq = at.CommandSequencer()

        def send(command):
            for datagram in seq.pack([command]):
                cmd.sendto(datagram, (a.ip, a.at_port))

        def wait(predicate):
            while True:
                navdata = parse_navdata(nav.recvfrom(4096)[0])
                if predicate(navdata):
                    return

        mode = "TRUE" if demo else "FALSE"
        rng = random.Random(0)
        for _ in range(repeats):
            time.sleep(rng.uniform(0.0, 0.1))  # at any phase of the navdata period, as a client would
            t0 = time.perf_counter()
            send(at.config("general:navdata_demo", mode))
            wait(lambda n: bool(n.state & DroneState.COMMAND_ACK))
            samples.append(time.perf_counter() - t0)
            send(at.ctrl(at.CTRL_ACK))
            wait(lambda n: not n.state & DroneState.COMMAND_ACK)
    return samples


def robot_latency(drone: VirtualDrone, demo: bool, repeats: int) -> list[float]:
    """Alternately forward and back, so that the drone stays mid-corridor."""
    a = drone.address
    robot = ARDrone(ARDroneConfig(ip=a.ip, at_port=a.at_port, navdata_port=a.navdata_port, video_port=a.video_port,
                                  control_port=a.control_port, image_width=128, image_height=72, navdata_demo=demo))
    hover = {"x.vel": 0.0, "y.vel": 0.0, "z.vel": 0.0, "yaw.vel": 0.0}
    samples = []
    robot.connect()
    try:
        robot.take_off()
        for i in range(repeats):
            end = time.monotonic() + 0.8
            while time.monotonic() < end:  # settle level
                robot.send_action(hover)
                time.sleep(0.03)
            sign = 1.0 if i % 2 == 0 else -1.0
            t0 = time.perf_counter()
            robot.send_action({**hover, "x.vel": sign})
            while sign * math.degrees(robot.get_observation()["pitch.pos"]) < 1.0:
                time.sleep(0.002)
            samples.append(time.perf_counter() - t0)
            robot.send_action(hover)
    finally:
        robot.disconnect()
    return samples


def decode_rate(frames: int) -> float:
    sim = Simulator(load_world("hallway"), SimConfig(image_width=640, image_height=360))
    sim.reset(0, airborne=True)
    encoder = H264Encoder(640, 360, fps=30, gop=15)
    stream = b""
    for i in range(frames):
        sim.step([0.6, 0.0, 0.0, 0.2], 1 / 30)
        stream += b"".join(encoder.encode(sim.render(), i, 33 * i))
    sim.close()
    parser, decoder = PaVEStreamParser(), H264Decoder(640, 360)
    t0 = time.perf_counter()
    decoded = 0
    for start in range(0, len(stream), 65536):  # the reads of the video socket
        for frame in parser.feed(stream[start:start + 65536]):
            decoded += decoder.decode(frame) is not None
    elapsed = time.perf_counter() - t0
    assert decoded == frames, (decoded, frames)
    return frames / elapsed


def end_to_end_rate(seconds: float) -> tuple[float, float]:
    """(frames/s the robot decoded, frames/s the virtual drone sent), 640x360 at 30 frames/s."""
    with VirtualDrone(VirtualDroneConfig(**FREE_PORTS, image_width=640, image_height=360, video_fps=30)) as drone:
        a = drone.address
        robot = ARDrone(ARDroneConfig(ip=a.ip, at_port=a.at_port, navdata_port=a.navdata_port,
                                      video_port=a.video_port, control_port=a.control_port))
        robot.connect()
        try:
            video = robot._client.video
            decoded0, sent0, t0 = video.decoder.decoded, drone.video_frames_sent, time.perf_counter()
            time.sleep(seconds)
            elapsed = time.perf_counter() - t0
            return (video.decoder.decoded - decoded0) / elapsed, (drone.video_frames_sent - sent0) / elapsed
        finally:
            robot.disconnect()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=40, help="latency samples per mode")
    parser.add_argument("--frames", type=int, default=150, help="640x360 frames to decode")
    parser.add_argument("--seconds", type=float, default=8.0, help="end-to-end video measurement")
    args = parser.parse_args()

    print("command-to-navdata latency, virtual AR.Drone on loopback")
    with VirtualDrone(VirtualDroneConfig(**FREE_PORTS, image_width=128, image_height=72, video_fps=10)) as drone:
        for demo in (True, False):
            name = "demo navdata (15 Hz) " if demo else "full navdata (200 Hz)"
            print(f"  AT*CONFIG -> ACK bit, {name}: {_summary(protocol_latency(drone, demo, args.repeats))}")
            drone.reset()
        for demo in (True, False):
            name = "demo navdata (15 Hz) " if demo else "full navdata (200 Hz)"
            samples = robot_latency(drone, demo, max(6, args.repeats // 4))
            print(f"  send_action -> pitch 1 deg, {name}: {_summary(samples)}")
            drone.reset()
    print("H.264 video at 640x360")
    print(f"  PaVE + H.264 decode + RGB, one thread: {decode_rate(args.frames):6.1f} frames/s")
    received, sent = end_to_end_rate(args.seconds)
    print(f"  virtual drone -> robot, 30 frames/s asked: {sent:5.1f} frames/s sent, {received:5.1f} decoded")


if __name__ == "__main__":
    main()
