"""Where the drone keyboard's keys come from: a display (pynput), a terminal, or a timed script.

Each source reports ``(key, pressed)`` events; a key is a lower-case character or ``"space"``.
pynput reports presses and releases. A terminal reports presses only (a held key arrives as the
terminal's auto-repeat), so the teleop counts a key as held for a moment after its last press.
A script plays back timed presses and releases, for a flight without a keyboard (tests, demos).
"""

from __future__ import annotations

import atexit
import contextlib
import logging
import os
import select
import sys
import threading
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass

logger = logging.getLogger(__name__)

KeyEvent = tuple[str, bool]  # (key, pressed)


class KeySource(ABC):
    reports_releases: bool = True

    @abstractmethod
    def start(self) -> None: ...

    @abstractmethod
    def events(self) -> list[KeyEvent]:
        """Events since the previous call, in order."""

    @abstractmethod
    def stop(self) -> None: ...


class _Queued(KeySource):
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._events: list[KeyEvent] = []

    def _put(self, key: str, pressed: bool) -> None:
        with self._lock:
            self._events.append((key, pressed))

    def events(self) -> list[KeyEvent]:
        with self._lock:
            events, self._events = self._events, []
        return events


class PynputKeys(_Queued):
    """Global key presses and releases from the display (X11, macOS, Windows)."""

    def __init__(self) -> None:
        super().__init__()
        from pynput import keyboard

        self._keyboard = keyboard
        self._listener = None

    def _name(self, key) -> str | None:
        if key == self._keyboard.Key.space:
            return "space"
        char = getattr(key, "char", None)
        return char.lower() if char else None

    def start(self) -> None:
        def on(pressed):
            def handler(key):
                name = self._name(key)
                if name is not None:
                    self._put(name, pressed)
            return handler

        self._listener = self._keyboard.Listener(on_press=on(True), on_release=on(False))
        self._listener.start()

    def stop(self) -> None:
        if self._listener is not None:
            self._listener.stop()
            self._listener = None


class TerminalKeys(_Queued):
    """Key presses from a terminal (stdin, or another terminal's device such as /dev/pts/3), read in
    cbreak mode without echo. Ctrl-C still interrupts. The terminal is restored on stop and at exit."""

    reports_releases = False

    def __init__(self, tty_path: str | None = None):
        super().__init__()
        self._tty_path = tty_path
        self._fd: int | None = None
        self._owns_fd = False
        self._saved = None
        self._running = False
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        import termios
        import tty

        if self._tty_path is None:
            self._fd = sys.stdin.fileno()
        else:
            self._fd = os.open(self._tty_path, os.O_RDONLY | os.O_NOCTTY)
            self._owns_fd = True
        self._saved = termios.tcgetattr(self._fd)
        if self._tty_path is None:
            # LeRobot's own recording-key reader may save and "restore" stdin after we changed it:
            # put back what the user had, last thing at exit, whatever ran before.
            atexit.register(_restore_terminal, self._fd, self._saved)
        tty.setcbreak(self._fd)
        attrs = termios.tcgetattr(self._fd)
        attrs[3] &= ~termios.ECHO
        termios.tcsetattr(self._fd, termios.TCSADRAIN, attrs)
        atexit.register(self.stop)
        self._running = True
        self._thread = threading.Thread(target=self._read, name="drone-keyboard-terminal", daemon=True)
        self._thread.start()

    def _byte(self, timeout_s: float) -> bytes:
        if not select.select([self._fd], [], [], timeout_s)[0]:
            return b""
        try:
            return os.read(self._fd, 1)
        except OSError:
            return b""

    def _read(self) -> None:
        while self._running:
            byte = self._byte(0.05)
            if not byte:
                continue
            if byte == b"\x1b":  # an escape sequence (arrows, function keys): not ours, skip it whole
                while self._byte(0.02):
                    pass
                continue
            if byte == b" ":
                self._put("space", True)
            elif byte.isalpha():
                self._put(byte.decode().lower(), True)

    def stop(self) -> None:
        self._running = False
        if self._thread is not None:
            self._thread.join(timeout=0.5)
            self._thread = None
        if self._fd is not None and self._saved is not None:
            _restore_terminal(self._fd, self._saved)
            self._saved = None
        if self._owns_fd and self._fd is not None:
            os.close(self._fd)
        self._fd = None
        with contextlib.suppress(Exception):
            atexit.unregister(self.stop)


def _restore_terminal(fd: int, attrs: list) -> None:
    import termios

    with contextlib.suppress(Exception):
        termios.tcsetattr(fd, termios.TCSADRAIN, attrs)


@dataclass(frozen=True)
class ScriptedPress:
    key: str
    start_s: float
    end_s: float | None  # None: a tap


class KeyScriptError(ValueError):
    pass


def parse_key_script(text: str) -> list[ScriptedPress]:
    """``"START[-END]:KEY, ..."``: seconds into the control loop (from the first read of the keys,
    after the robot has connected) at which KEY is pressed (and released at END; without END it is
    tapped), e.g. ``"0.5:t, 2-4:w, 5:h"``: take off, fly forward 2 s, land."""
    presses = []
    for item in (part.strip() for part in text.split(",")):
        if not item:
            continue
        when, sep, key = item.partition(":")
        key = key.strip().lower()
        try:
            if not sep or not key or (len(key) != 1 and key != "space"):
                raise ValueError
            start, dash, end = when.partition("-")
            press = ScriptedPress(key, float(start), float(end) if dash else None)
        except ValueError:
            raise KeyScriptError(f"key script item {item!r}: write START[-END]:KEY in seconds, e.g. "
                                 "'0.5:t' (tap t at 0.5 s) or '2-4:w' (hold w from 2 s to 4 s)") from None
        if press.start_s < 0 or (press.end_s is not None and press.end_s <= press.start_s):
            raise KeyScriptError(f"key script item {item!r}: times must be >= 0 and END after START")
        presses.append(press)
    if not presses:
        raise KeyScriptError("the key script is empty: give at least one START[-END]:KEY item")
    return sorted(presses, key=lambda p: p.start_s)


class ScriptedKeys(KeySource):
    """Plays back a key script against the clock, from the first ``events()`` call."""

    def __init__(self, script: str, clock=time.monotonic):
        self._presses = parse_key_script(script)
        self._clock = clock
        self._start: float | None = None
        self._pending: list[tuple[float, KeyEvent]] = []

    def start(self) -> None:
        self._start = None
        timeline = []
        for p in self._presses:
            timeline.append((p.start_s, (p.key, True)))
            # A tap is released at the next poll after its press; a hold at its end.
            timeline.append((p.start_s if p.end_s is None else p.end_s, (p.key, False)))
        self._pending = sorted(timeline, key=lambda item: item[0])

    def events(self) -> list[KeyEvent]:
        if self._start is None:
            self._start = self._clock()
        elapsed = self._clock() - self._start
        events = []
        while self._pending and self._pending[0][0] <= elapsed:
            events.append(self._pending.pop(0)[1])
        return events

    @property
    def finished(self) -> bool:
        return not self._pending

    def stop(self) -> None:
        self._pending = []


def _pynput_usable() -> bool:
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        return False  # headless, or Wayland without X: pynput cannot capture global keys
    try:
        import pynput  # noqa: F401
    except Exception:
        return False
    return True


def open_key_source(kind: str, script: str | None = None, tty_path: str | None = None) -> KeySource:
    """The source ``kind`` names ("auto", "pynput", "terminal", "script"), or a clear error."""
    if kind == "script":
        if not script:
            raise ValueError("--teleop.key_source=script needs --teleop.key_script, e.g. '0.5:t,2-4:w,5:h'")
        return ScriptedKeys(script)
    if kind == "pynput" or (kind == "auto" and tty_path is None and _pynput_usable()):
        if not _pynput_usable():
            raise ConnectionError("--teleop.key_source=pynput needs a display (X11) and `pip install pynput`")
        return PynputKeys()
    if kind in ("terminal", "auto"):
        if tty_path is not None or sys.stdin.isatty():
            return TerminalKeys(tty_path)
        raise ConnectionError(
            "drone_keyboard has no keys to read: there is no display for pynput and stdin is not a terminal. "
            "Run it in a terminal, give --teleop.tty=/dev/pts/N (a terminal of yours, see `tty`), or fly a "
            "timed script with --teleop.key_source=script --teleop.key_script='0.5:t,2-4:w,5:h'")
    raise ValueError(f"--teleop.key_source={kind!r}: choose auto, pynput, terminal or script")
