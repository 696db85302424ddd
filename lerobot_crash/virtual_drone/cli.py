"""`lerobot-crash virtual-drone`: a virtual AR.Drone 2.0 on this machine, until Ctrl-C."""

from __future__ import annotations

import argparse
import logging
import signal
import threading

from lerobot_crash.envs.sim import FloorPlanError, world_names


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="lerobot-crash virtual-drone",
        description="Serve a simulated AR.Drone 2.0 on the drone's ports and protocol (AT commands, navdata, "
                    "PaVE/H.264 video, configuration), to fly with --robot.type=ardrone --robot.ip=<host>.")
    p.add_argument("--world", default="hallway",
                   help=f"world to fly in: {', '.join(world_names())}, or a floor-plan file (.yaml)")
    p.add_argument("--pose", type=int, default=0, choices=range(5), help="start pose of the world (0-4)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default: loopback only)")
    p.add_argument("--at-port", type=int, default=5556, help="AT commands, UDP")
    p.add_argument("--navdata-port", type=int, default=5554, help="navdata, UDP")
    p.add_argument("--video-port", type=int, default=5555, help="video, TCP")
    p.add_argument("--control-port", type=int, default=5559, help="configuration dump, TCP")
    p.add_argument("--width", type=int, default=640, help="camera image width (the drone's 360p: 640)")
    p.add_argument("--height", type=int, default=360, help="camera image height (360)")
    p.add_argument("--fps", type=float, default=30.0, help="video frames per second (30)")
    p.add_argument("--seed", type=int, default=0, help="seed of the sensor noise")
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.width <= 0 or args.height <= 0 or args.width % 2 or args.height % 2 or args.fps <= 0:
        print("lerobot-crash virtual-drone: --width/--height must be positive and even, --fps positive")
        return 2
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s", datefmt="%H:%M:%S")
    from lerobot_crash.virtual_drone import VirtualDrone, VirtualDroneConfig

    config = VirtualDroneConfig(world=args.world, pose=args.pose, host=args.host, at_port=args.at_port,
                                navdata_port=args.navdata_port, video_port=args.video_port,
                                control_port=args.control_port, image_width=args.width,
                                image_height=args.height, video_fps=args.fps, seed=args.seed)
    try:
        drone = VirtualDrone(config).start()
    except (FloorPlanError, OSError) as exc:
        print(f"lerobot-crash virtual-drone: {exc}")
        return 1
    a = drone.address
    ports = "".join(f" --robot.{name}={getattr(a, name)}" for name, default in
                    (("at_port", 5556), ("navdata_port", 5554), ("video_port", 5555), ("control_port", 5559))
                    if getattr(a, name) != default)
    print(f"virtual AR.Drone 2.0 in {args.world} on {a.ip}: AT {a.at_port}/udp, navdata {a.navdata_port}/udp, "
          f"video {a.video_port}/tcp, control {a.control_port}/tcp\n"
          f"fly it:  lerobot-teleoperate --robot.type=ardrone --robot.ip={a.ip}{ports} "
          "--teleop.type=drone_keyboard\nCtrl-C stops it.", flush=True)
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    try:
        stop.wait()
    except KeyboardInterrupt:
        pass
    finally:
        drone.stop()
    return 0
