"""The virtual AR.Drone 2.0: the simulator behind the drone's four ports and protocol.

One thread flies the drone in real time: it reads AT commands (UDP), steps the simulator with what
they ask, sends navdata (UDP) at the drone's rates, answers configuration requests (TCP 5559) and
renders the camera. Another encodes the images to H.264 and streams them, PaVE-framed, to the
client of TCP 5555. ``faults`` makes the link as bad as Wi-Fi gets, for tests.

Python::

    from lerobot_crash.virtual_drone import VirtualDrone, VirtualDroneConfig

    with VirtualDrone(VirtualDroneConfig(world="hallway", at_port=0, navdata_port=0, video_port=0,
                                         control_port=0, image_width=128, image_height=72)) as drone:
        ports = drone.address          # the ports actually bound (0 asks the system for free ones)
        ...                            # fly ARDrone(ARDroneConfig(ip=ports.ip, at_port=ports.at_port, ...))
        drone.state()                  # the simulated drone's true state, now
"""

from __future__ import annotations

import logging
import queue
import random
import select
import socket
import struct
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from lerobot_crash.envs.sim import SimConfig, Simulator, load_world
from lerobot_crash.envs.sim import DroneState as SimState
from lerobot_crash.robots.ardrone.protocol.client import DroneAddress
from lerobot_crash.robots.ardrone.protocol.navdata import NAVDATA_WAKE, ControlState
from lerobot_crash.virtual_drone.camera import H264Encoder
from lerobot_crash.virtual_drone.firmware import Firmware

logger = logging.getLogger(__name__)

GRAVITY_REST = np.array([0.0, 0.0, 9.81])


@dataclass
class VirtualDroneConfig:
    # World to fly in (``lerobot-crash worlds`` lists them) and the start pose (0-4) the drone stands on.
    world: str = "hallway"
    pose: int = 0
    # Address to serve on: loopback, so only this machine can fly it.
    host: str = "127.0.0.1"
    # The drone's ports (0: any free port; ``VirtualDrone.address`` tells which).
    at_port: int = 5556
    navdata_port: int = 5554
    video_port: int = 5555
    control_port: int = 5559
    # Camera render and stream size and rate: the real drone's 360p at 30 frames/s.
    image_width: int = 640
    image_height: int = 360
    video_fps: float = 30.0
    # An IDR frame every this many seconds (the decoder can only start, or restart, at one).
    idr_interval_s: float = 0.5
    # Seed of the simulated sensors' noise.
    seed: int = 0


@dataclass
class Faults:
    """Link faults to inject (the defaults: a perfect link). Change them at any time."""

    navdata_drop_rate: float = 0.0  # share of navdata packets never sent
    navdata_corrupt_rate: float = 0.0  # share sent with a wrong checksum
    navdata_blackout: bool = False  # no navdata at all (commands still arrive)
    link_cut: bool = False  # Wi-Fi gone: no navdata, no video, commands lost
    truncate_video_frames: int = 0  # cut the next this many video frames short
    seed: int = 0
    rng: random.Random = field(init=False, repr=False)

    def __post_init__(self):
        self.rng = random.Random(self.seed)


def _bind(kind: int, host: str, port: int) -> socket.socket:
    sock = socket.socket(socket.AF_INET, kind)
    if kind == socket.SOCK_STREAM:  # restart at once after a stop (TIME_WAIT); on UDP it would share the port
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise OSError(f"cannot serve the virtual drone on {host}:{port} ({exc}): is another one running? "
                      "Choose other ports with --at-port/--navdata-port/--video-port/--control-port") from exc
    if kind == socket.SOCK_STREAM:
        sock.listen(2)
    return sock


class VirtualDrone:
    def __init__(self, config: VirtualDroneConfig | None = None):
        self.config = config or VirtualDroneConfig()
        c = self.config
        self.faults = Faults()
        self.sim = Simulator(load_world(c.world), SimConfig(image_width=c.image_width,
                                                            image_height=c.image_height, seed=c.seed))
        self.sim.reset(c.pose, airborne=False)
        self.firmware = Firmware(self.sim, start_pose=c.pose)
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._sockets: list[socket.socket] = []
        self._frames: queue.Queue[tuple[np.ndarray, int, int]] = queue.Queue(maxsize=1)
        self._video_client: socket.socket | None = None
        self._control_clients: list[socket.socket] = []
        self._navdata_client: tuple[str, int] | None = None
        self._threads: list[threading.Thread] = []
        self._acc_peak: np.ndarray | None = None
        self._reset_video = threading.Event()
        self.video_frames_sent = 0
        self.navdata_sent = 0
        self.collisions: list = []  # every contact the simulator reported, in order
        self._last_contact_s = -1.0
        self._reported_phase = "landed"
        self.address: DroneAddress | None = None

    # -- lifecycle ---------------------------------------------------------------------------------

    def start(self) -> VirtualDrone:
        c = self.config
        try:
            self._at = _bind(socket.SOCK_DGRAM, c.host, c.at_port)
            self._navdata = _bind(socket.SOCK_DGRAM, c.host, c.navdata_port)
            self._video = _bind(socket.SOCK_STREAM, c.host, c.video_port)
            self._control = _bind(socket.SOCK_STREAM, c.host, c.control_port)
        except OSError:
            self.stop()
            raise
        self._sockets = [self._at, self._navdata, self._video, self._control]
        for sock in (self._at, self._navdata, self._control):
            sock.setblocking(False)
        self._video.settimeout(0.2)
        self.address = DroneAddress(c.host, self._at.getsockname()[1], self._navdata.getsockname()[1],
                                    self._video.getsockname()[1], self._control.getsockname()[1])
        self._boot = time.monotonic()
        self._threads = [threading.Thread(target=self._fly, name="virtual-ardrone", daemon=True),
                         threading.Thread(target=self._stream_video, name="virtual-ardrone-video", daemon=True)]
        for thread in self._threads:
            thread.start()
        a = self.address
        logger.debug("virtual AR.Drone in %s on %s: AT %d, navdata %d, video %d, control %d", c.world,
                    c.host, a.at_port, a.navdata_port, a.video_port, a.control_port)
        return self

    def stop(self) -> None:
        self._stop.set()
        for thread in self._threads:
            thread.join(timeout=3.0)
        for sock in [*self._sockets, *self._control_clients, *([self._video_client] if self._video_client else [])]:
            sock.close()
        self._sockets = []

    def __enter__(self) -> VirtualDrone:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    # -- what a test may look at or do ------------------------------------------------------------

    def state(self) -> SimState:
        """The simulated drone's true state."""
        with self._lock:
            return self.sim.state()

    def reset(self, pose: int | None = None) -> None:
        """Put the drone back, landed, at a start pose (the configured one by default)."""
        with self._lock:
            self.sim.reset(self.config.pose if pose is None else pose, airborne=False)
            self.firmware = Firmware(self.sim, start_pose=self.config.pose if pose is None else pose)
            self._rebase_clock()
            self._last_contact_s = -1.0

    def reset_video_connection(self) -> None:
        """Drop the video connection abruptly (TCP reset), as a Wi-Fi hiccup does."""
        self._reset_video.set()

    # -- the flight loop ---------------------------------------------------------------------------

    def _rebase_clock(self) -> None:
        self._sim_origin = time.monotonic()
        self._steps = 0

    def _fly(self) -> None:
        try:
            self._fly_until_stopped()
        finally:
            with self._lock:
                self.sim.close()  # the renderer's GL context belongs to this thread

    def _fly_until_stopped(self) -> None:
        dt = self.sim.model.opt.timestep
        self._rebase_clock()
        next_navdata = next_frame = time.monotonic()
        frame_number = 0
        while not self._stop.is_set():
            now = time.monotonic()
            self._receive_commands(now)
            self._receive_wakes()
            with self._lock:
                due = int((now - self._sim_origin) / dt) - self._steps
                if due > round(0.1 / dt):  # far behind (a slow machine): run slower than real time
                    self._sim_origin += (due - round(0.1 / dt)) * dt
                    due = round(0.1 / dt)
                if due > 0:
                    info = self.sim.step(self.firmware.action(), due * dt)
                    self._steps += due
                    if info.collision is not None:
                        self.collisions.append(info.collision)
                        if info.collision.time_s - self._last_contact_s > 0.5:  # a new hit, not the same scrape
                            logger.info("hit the %s", info.collision.surface)
                        self._last_contact_s = info.collision.time_s
                state = self.sim.state()
                if self._acc_peak is None or _jolt(state.accelerometer) > _jolt(self._acc_peak):
                    self._acc_peak = state.accelerometer
                self.firmware.update(now, state)
                phase = _phase(self.firmware)
                if phase != self._reported_phase:
                    self._reported_phase = phase
                    logger.info("%s at %.2f m", phase, state.altitude_m)
                self._serve_control()
                if now >= next_navdata:
                    self._send_navdata(state, now)
                    next_navdata = max(next_navdata + self.firmware.navdata_period_s, now)
                if now >= next_frame:
                    next_frame = max(next_frame + 1.0 / self.config.video_fps, now)
                    if self._video_client is not None and not self.faults.link_cut:
                        self._offer_frame(self.sim.render(), frame_number, round(1000 * (now - self._boot)))
                        frame_number += 1
            wake = min(next_navdata, next_frame, now + dt)
            self._stop.wait(max(0.0, wake - time.monotonic()))

    def _receive_commands(self, now: float) -> None:
        while True:
            try:
                datagram, _ = self._at.recvfrom(2048)
            except (BlockingIOError, OSError):
                return
            if self.faults.link_cut:
                continue
            with self._lock:
                self.firmware.receive(datagram, now)

    def _receive_wakes(self) -> None:
        while True:
            try:
                data, sender = self._navdata.recvfrom(2048)
            except (BlockingIOError, OSError):
                return
            if self.faults.link_cut or data[:4] != NAVDATA_WAKE:
                continue
            self._navdata_client = sender

    def _send_navdata(self, state: SimState, now: float) -> None:
        faults = self.faults
        accelerometer = state.accelerometer if self._acc_peak is None else self._acc_peak
        self._acc_peak = None
        packet = self.firmware.navdata_packet(state, accelerometer, now - self._boot)
        if self._navdata_client is None or faults.link_cut or faults.navdata_blackout:
            return
        if faults.navdata_drop_rate and faults.rng.random() < faults.navdata_drop_rate:
            return
        if faults.navdata_corrupt_rate and faults.rng.random() < faults.navdata_corrupt_rate:
            packet = packet[:-1] + bytes([packet[-1] ^ 0x5A])
        try:
            self._navdata.sendto(packet, self._navdata_client)
            self.navdata_sent += 1
        except OSError as exc:
            logger.debug("navdata send failed: %s", exc)

    def _serve_control(self) -> None:
        try:
            client, _ = self._control.accept()
            client.setblocking(False)
            self._control_clients.append(client)
        except (BlockingIOError, OSError):
            pass
        if self.firmware.config_dump_requested:
            self.firmware.config_dump_requested = False
            dump = self.firmware.configuration_dump()
            for client in list(self._control_clients):
                try:
                    client.sendall(dump)
                except OSError:
                    self._control_clients.remove(client)
                    client.close()

    # -- video -------------------------------------------------------------------------------------

    def _offer_frame(self, image: np.ndarray, number: int, timestamp_ms: int) -> None:
        try:
            self._frames.get_nowait()  # the encoder is behind: the older frame is dropped, as on the drone
        except queue.Empty:
            pass
        self._frames.put_nowait((image, number, timestamp_ms))

    def _stream_video(self) -> None:
        c = self.config
        gop = max(1, round(c.idr_interval_s * c.video_fps))
        while not self._stop.is_set():
            try:
                client, _ = self._video.accept()
            except TimeoutError:
                continue
            except OSError:
                return
            if self._video_client is not None:
                self._video_client.close()
            self._video_client = client
            encoder = H264Encoder(c.image_width, c.image_height, c.video_fps, gop)
            try:
                self._serve_video_client(client, encoder)
            except OSError as exc:
                logger.info("video client gone: %s", exc)
            finally:
                if self._video_client is client:
                    self._video_client = None
                client.close()

    def _serve_video_client(self, client: socket.socket, encoder: H264Encoder) -> None:
        client.settimeout(1.0)
        while not self._stop.is_set():
            if self._reset_video.is_set():
                self._reset_video.clear()
                # SO_LINGER 0: close() sends a TCP reset, as a dropped Wi-Fi link would leave it.
                client.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
                return
            if select.select([self._video], [], [], 0)[0]:
                return  # a new client is waiting: the drone streams to the latest one
            try:
                image, number, timestamp_ms = self._frames.get(timeout=0.2)
            except queue.Empty:
                continue
            for frame in encoder.encode(image, number, timestamp_ms):
                if self.faults.truncate_video_frames > 0:
                    self.faults.truncate_video_frames -= 1
                    frame = frame[:64 + (len(frame) - 64) // 2]
                client.sendall(frame)
                self.video_frames_sent += 1


def _phase(firmware: Firmware) -> str:
    """What the drone is doing, in the words of a log line (flying and hovering are one)."""
    if firmware.emergency:
        return "emergency"
    state = firmware.control_state
    return "flying" if state in (ControlState.FLYING, ControlState.HOVERING) else state.name.lower().replace("_", " ")


def _jolt(acc: np.ndarray) -> float:
    return float(np.linalg.norm(acc - GRAVITY_REST))
