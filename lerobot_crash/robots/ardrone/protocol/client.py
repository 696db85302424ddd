"""The four links to an AR.Drone 2.0, each kept alive by its own thread.

- ``CommandLink`` (UDP 5556): every 30 ms one datagram with AT*REF (the fly and emergency bits as
  they should be now) and AT*PCMD (the current motion, or hover); one-off commands (configuration,
  flat trim...) go out as soon as they are queued. A hook runs before each periodic datagram so the
  caller's safety rules act at the same rate, even when its own loop has stalled.
- ``NavdataLink`` (UDP 5554): wakes the drone with ``01 00 00 00``, keeps the newest packet, drops and
  counts bad ones, wakes the drone again when the stream goes quiet (as ARDroneLib does after 1 s).
- ``VideoLink`` (TCP 5555): reassembles PaVE frames, decodes H.264 from an IDR on, keeps the newest
  image, and reconnects by itself when the connection drops or stalls.
- ``read_configuration`` (TCP 5559): the configuration dump the drone sends after AT*CTRL=4.

``ARDroneClient`` ties them together and adds the AT*CONFIG acknowledgement handshake. Nothing here
raises into the caller's control loop once the links are open: failures are counted and logged.
"""

from __future__ import annotations

import logging
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from lerobot_crash.robots.ardrone.protocol import at_commands as at
from lerobot_crash.robots.ardrone.protocol.navdata import (
    NAVDATA_WAKE,
    DroneState,
    Navdata,
    NavdataReceiver,
)
from lerobot_crash.robots.ardrone.protocol.pave import PaVEStreamParser
from lerobot_crash.robots.ardrone.protocol.video import H264Decoder

logger = logging.getLogger(__name__)

# The rate at which ARDroneLib sends commands; the drone hovers after 2 s without any.
COMMAND_PERIOD_S = 0.03
# ARDroneLib wakes the navdata stream again after this long without a packet.
NAVDATA_WAKE_INTERVAL_S = 1.0


@dataclass(frozen=True)
class DroneAddress:
    ip: str = "192.168.1.1"
    at_port: int = 5556
    navdata_port: int = 5554
    video_port: int = 5555
    control_port: int = 5559


Motion = tuple[float, float, float, float]  # PCMD roll, pitch, gaz, yaw


class CommandLink:
    def __init__(self, address: DroneAddress, period_s: float = COMMAND_PERIOD_S):
        self.address = address
        self.period_s = period_s
        self.before_send: Callable[[], None] | None = None
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sequencer = at.CommandSequencer()
        self._lock = threading.Lock()
        self._fly = False
        self._emergency_bit = False
        self._motion: Motion | None = None
        self._queued: list[list[at.ATCommand]] = []
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ardrone-commands", daemon=True)
        self.datagrams_sent = 0
        self.send_errors = 0

    def start(self) -> None:
        self._thread.start()

    def set_fly(self, fly: bool) -> None:
        with self._lock:
            self._fly = fly

    @property
    def fly(self) -> bool:
        return self._fly

    def set_emergency_bit(self, on: bool) -> None:
        with self._lock:
            self._emergency_bit = on

    def set_motion(self, motion: Motion | None) -> None:
        """PCMD arguments to repeat every tick, or None to hover."""
        with self._lock:
            self._motion = motion

    @property
    def motion(self) -> Motion | None:
        return self._motion

    def send_once(self, *commands: at.ATCommand) -> None:
        """Send these commands together, in one datagram, now."""
        with self._lock:
            self._queued.append(list(commands))
        self._wake.set()

    def _tick(self, periodic: bool) -> None:
        if periodic and self.before_send is not None:
            try:
                self.before_send()
            except Exception:  # a safety hook must never stop the command stream
                logger.exception("command hook failed")
        with self._lock:
            motion = self._motion
            groups = [[at.ref(takeoff=self._fly, emergency=self._emergency_bit),
                       at.hover() if motion is None else at.pcmd(*motion)]] if periodic else []
            groups += self._queued
            self._queued = []
        for group in groups:
            for datagram in self._sequencer.pack(group):
                try:
                    self._sock.sendto(datagram, (self.address.ip, self.address.at_port))
                    self.datagrams_sent += 1
                except OSError as exc:
                    self.send_errors += 1
                    if self.send_errors == 1 or self.send_errors % 100 == 0:
                        logger.warning("AT command send failed (%d so far): %s", self.send_errors, exc)

    def _run(self) -> None:
        next_tick = time.monotonic()
        while not self._stop.is_set():
            self._tick(periodic=True)
            next_tick += self.period_s
            if next_tick < time.monotonic() - self.period_s:  # fell far behind (suspended): no burst
                next_tick = time.monotonic()
            while not self._stop.is_set() and self._wake.wait(max(0.0, next_tick - time.monotonic())):
                self._wake.clear()
                self._tick(periodic=False)

    def close(self) -> None:
        self._stop.set()
        self._wake.set()
        if self._thread.is_alive():
            self._thread.join(timeout=1.0)
        self._sock.close()


class NavdataLink:
    def __init__(self, address: DroneAddress, wake_interval_s: float = NAVDATA_WAKE_INTERVAL_S):
        self.address = address
        self.wake_interval_s = wake_interval_s
        self.receiver = NavdataReceiver()
        self.listeners: list[Callable[[Navdata], None]] = []
        self.latest: Navdata | None = None
        self.latest_time: float | None = None  # time.monotonic() of the newest good packet
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.settimeout(0.1)
        self._cond = threading.Condition()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ardrone-navdata", daemon=True)
        self.wakes_sent = 0

    def start(self) -> None:
        self._wake()
        self._thread.start()

    def _wake(self) -> None:
        try:
            self._sock.sendto(NAVDATA_WAKE, (self.address.ip, self.address.navdata_port))
            self.wakes_sent += 1
        except OSError as exc:
            logger.debug("navdata wake failed: %s", exc)
        self._last_wake = time.monotonic()

    @property
    def age_s(self) -> float:
        """Seconds since the newest good packet (infinite before the first)."""
        return float("inf") if self.latest_time is None else time.monotonic() - self.latest_time

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                packet, _ = self._sock.recvfrom(65535)
            except TimeoutError:
                packet = None
            except OSError:
                if self._stop.is_set():
                    return
                packet = None
                time.sleep(0.05)  # e.g. ICMP port unreachable on loopback: the drone is not up yet
            now = time.monotonic()
            if packet is None:
                if self.age_s > self.wake_interval_s and now - self._last_wake > self.wake_interval_s:
                    self.receiver.reset_sequence()
                    self._wake()
                continue
            navdata = self.receiver.feed(packet)
            if navdata is None:
                continue
            with self._cond:
                self.latest, self.latest_time = navdata, now
                self._cond.notify_all()
            for listener in self.listeners:
                try:
                    listener(navdata)
                except Exception:
                    logger.exception("navdata listener failed")

    def wait_for(self, predicate: Callable[[Navdata], bool], timeout_s: float) -> Navdata | None:
        """The first packet (the current one included) for which ``predicate`` holds, or None."""
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                if self.latest is not None and predicate(self.latest):
                    return self.latest
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                self._cond.wait(remaining)

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=1.0)
        self._sock.close()


class VideoLink:
    def __init__(self, address: DroneAddress, width: int, height: int, stall_timeout_s: float = 2.0):
        self.address = address
        self.stall_timeout_s = stall_timeout_s
        self.parser = PaVEStreamParser()
        self.decoder = H264Decoder(width, height)
        self.latest_image: np.ndarray | None = None
        self.latest_time: float | None = None
        self.connections = 0
        self.connection_errors = 0
        self._cond = threading.Condition()
        self._stop = threading.Event()
        self._sock: socket.socket | None = None
        self._thread = threading.Thread(target=self._run, name="ardrone-video", daemon=True)

    def start(self) -> None:
        self._thread.start()

    @property
    def age_s(self) -> float:
        return float("inf") if self.latest_time is None else time.monotonic() - self.latest_time

    def _run(self) -> None:
        backoff = 0.1
        while not self._stop.is_set():
            try:
                self._stream()
                backoff = 0.1
            except OSError as exc:
                if self._stop.is_set():
                    return
                self.connection_errors += 1
                if self.connection_errors == 1 or self.connection_errors % 20 == 0:
                    logger.warning("video link: %s; reconnecting (%d errors so far)", exc, self.connection_errors)
            finally:
                if self._sock is not None:
                    self._sock.close()
                    self._sock = None
                # What was in flight belongs to the old connection; the new one starts with an IDR.
                self.parser.reset()
                self.decoder.reset()
            self._stop.wait(backoff)
            backoff = min(1.0, backoff * 2)

    def _stream(self) -> None:
        self._sock = socket.create_connection((self.address.ip, self.address.video_port), timeout=1.0)
        self._sock.settimeout(0.25)
        self.connections += 1
        last_data = time.monotonic()
        while not self._stop.is_set():
            try:
                data = self._sock.recv(65536)
            except TimeoutError:
                if time.monotonic() - last_data > self.stall_timeout_s:
                    raise TimeoutError(f"no video for {self.stall_timeout_s} s") from None
                continue
            if not data:
                raise ConnectionResetError("the drone closed the video connection")
            last_data = time.monotonic()
            for frame in self.parser.feed(data):
                image = self.decoder.decode(frame)
                if image is not None:
                    with self._cond:
                        self.latest_image, self.latest_time = image, time.monotonic()
                        self._cond.notify_all()

    def wait_for_image(self, timeout_s: float, newer_than: float | None = None) -> np.ndarray | None:
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while self.latest_image is None or (newer_than is not None and self.latest_time <= newer_than):
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                self._cond.wait(remaining)
            return self.latest_image

    def close(self) -> None:
        self._stop.set()
        sock = self._sock
        if sock is not None:
            try:
                sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)


def parse_configuration(text: str) -> dict[str, str]:
    """``key = value`` lines of the configuration dump."""
    values: dict[str, str] = {}
    for line in text.splitlines():
        key, sep, value = line.partition("=")
        if sep:
            values[key.strip()] = value.strip()
    return values


class ARDroneClient:
    def __init__(self, address: DroneAddress, video_size: tuple[int, int] = (640, 360),
                 command_period_s: float = COMMAND_PERIOD_S):
        self.address = address
        self.commands = CommandLink(address, command_period_s)
        self.navdata = NavdataLink(address)
        self.video = VideoLink(address, *video_size)
        self.navdata.listeners.append(self._acknowledge_watchdog)
        self._last_comwdg = 0.0

    def open(self) -> None:
        self.navdata.start()
        self.commands.start()

    def start_video(self) -> None:
        self.video.start()

    def _acknowledge_watchdog(self, navdata: Navdata) -> None:
        # ARDroneLib answers a com-watchdog flag with AT*COMWDG, except in bootstrap mode.
        now = time.monotonic()
        if (navdata.state & DroneState.COM_WATCHDOG and not navdata.state & DroneState.NAVDATA_BOOTSTRAP
                and now - self._last_comwdg > 0.1):
            self._last_comwdg = now
            self.commands.send_once(at.comwdg())

    def configure(self, key: str, value: str, ids: tuple[str, str, str] | None, timeout_s: float = 1.0) -> bool:
        """Write one setting and wait for the drone's acknowledgement (navdata state bit 6), then
        clear it with AT*CTRL=5, as ARDroneLib does. ``ids`` (session, profile, application) are
        sent first as AT*CONFIG_IDS, in the same datagram, when given."""
        ack = DroneState.COMMAND_ACK
        if self.navdata.wait_for(lambda n: not n.state & ack, 0.0) is None:
            self.commands.send_once(at.ctrl(at.CTRL_ACK))
            self.navdata.wait_for(lambda n: not n.state & ack, timeout_s)
        group = ([at.config_ids(*ids)] if ids is not None else []) + [at.config(key, value)]
        self.commands.send_once(*group)
        acked = self.navdata.wait_for(lambda n: bool(n.state & ack), timeout_s) is not None
        self.commands.send_once(at.ctrl(at.CTRL_ACK))
        self.navdata.wait_for(lambda n: not n.state & ack, timeout_s)
        return acked

    def read_configuration(self, timeout_s: float = 2.0, quiet_s: float = 0.3) -> dict[str, str]:
        """The drone's configuration, from its dump on the control port."""
        with socket.create_connection((self.address.ip, self.address.control_port), timeout=timeout_s) as sock:
            self.commands.send_once(at.ctrl(at.CTRL_GET_CONFIG))
            chunks: list[bytes] = []
            deadline = time.monotonic() + timeout_s
            sock.settimeout(quiet_s)
            while time.monotonic() < deadline:
                try:
                    data = sock.recv(65536)
                except TimeoutError:
                    if chunks:
                        break
                    continue
                if not data:
                    break
                chunks.append(data)
        return parse_configuration(b"".join(chunks).replace(b"\0", b"").decode("ascii", "replace"))

    def close(self) -> None:
        self.video.close()
        self.commands.close()
        self.navdata.close()
