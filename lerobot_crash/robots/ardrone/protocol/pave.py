"""PaVE: Parrot Video Encapsulation, the header before each H.264 frame on TCP 5555
(ARDroneLib ``video_encapsulation.h``).

The header is little-endian: "PaVE", u8 version, u8 codec, u16 header size, u32 payload size, u16
encoded width/height (640 x 368: whole macroblocks), u16 display width/height (640 x 360), u32 frame
number, u32 timestamp (ms), chunk fields, u8 frame type (1 IDR, 2 I, 3 P, 4 headers), ... 64 bytes in
all on the 2.0 firmware. A reader skips whatever of ``header_size`` exceeds the fields it knows.

TCP carries a byte stream: one read may end inside a frame or hold several. ``PaVEStreamParser``
reassembles frames, resynchronises on the "PaVE" signature after garbage, and drops a frame whose
payload is cut short by the next header (a truncated frame), counting each.
"""

from __future__ import annotations

import enum
import struct
from collections import Counter
from dataclasses import dataclass

SIGNATURE = b"PaVE"
VERSION = 3

# signature, version, codec, header_size, payload_size, encoded w/h, display w/h, frame_number,
# timestamp, total_chunks, chunk_index, frame_type, control, stream_byte_position (2 x u32),
# stream_id, total_slices, slice_index, header1_size (SPS), header2_size (PPS), 2 reserved,
# advertised_size, 12 reserved.
_HEADER = struct.Struct("<4sBBHIHHHHIIBBBBIIHBBBB2sI12s")
HEADER_SIZE = _HEADER.size  # 64
# Bytes a header must have for the fields read here (through header2_size).
_MIN_HEADER_SIZE = struct.calcsize("<4sBBHIHHHHIIBBBBIIHBBBB")
_PREFIX = struct.Struct("<4sBBHI")
# A payload larger than this is not a frame but garbage that happens to start with "PaVE".
MAX_PAYLOAD_BYTES = 4 * 1024 * 1024
MAX_HEADER_BYTES = 1024


class VideoCodec(enum.IntEnum):
    UNKNOWN = 0
    VLIB = 1
    P264 = 2
    MPEG4_VISUAL = 3
    MPEG4_AVC = 4  # H.264


class FrameType(enum.IntEnum):
    UNKNOWN = 0
    IDR = 1  # stream headers (SPS, PPS) followed by an IDR frame: decoding may start here
    I = 2  # noqa: E741 (the SDK's name)
    P = 3
    HEADERS = 4


@dataclass(frozen=True)
class PaVEHeader:
    payload_size: int
    encoded_width: int
    encoded_height: int
    display_width: int
    display_height: int
    frame_number: int
    timestamp_ms: int
    frame_type: int
    version: int = VERSION
    codec: int = VideoCodec.MPEG4_AVC
    header_size: int = HEADER_SIZE
    control: int = 0
    stream_id: int = 0
    total_slices: int = 1
    slice_index: int = 0
    header1_size: int = 0  # SPS bytes at the start of the payload
    header2_size: int = 0  # PPS bytes after them


@dataclass(frozen=True)
class PaVEFrame:
    header: PaVEHeader
    payload: bytes


def encode_frame(header: PaVEHeader, payload: bytes) -> bytes:
    if header.payload_size != len(payload):
        raise ValueError(f"header says {header.payload_size} payload bytes, got {len(payload)}")
    packed = _HEADER.pack(SIGNATURE, header.version, header.codec, HEADER_SIZE, header.payload_size,
                          header.encoded_width, header.encoded_height, header.display_width,
                          header.display_height, header.frame_number, header.timestamp_ms, 1, 0,
                          header.frame_type, header.control, 0, 0, header.stream_id, header.total_slices,
                          header.slice_index, header.header1_size, header.header2_size, b"\0\0", 0,
                          bytes(12))
    return packed + payload


def _plausible_prefix(buffer: bytes | bytearray, at: int) -> tuple[int, int] | None:
    """(header_size, payload_size) if a header that makes sense starts at ``at``, else None."""
    if len(buffer) - at < _PREFIX.size:
        return None
    signature, _version, _codec, header_size, payload_size = _PREFIX.unpack_from(buffer, at)
    if signature != SIGNATURE:
        return None
    if not _MIN_HEADER_SIZE <= header_size <= MAX_HEADER_BYTES or payload_size > MAX_PAYLOAD_BYTES:
        return None
    return header_size, payload_size


def parse_header(buffer: bytes | bytearray, at: int = 0) -> PaVEHeader:
    """The header at ``at`` (the caller has checked that ``header_size`` bytes are there)."""
    v = struct.unpack_from("<4sBBHIHHHHIIBBBBIIHBBBB", buffer, at)
    return PaVEHeader(version=v[1], codec=v[2], header_size=v[3], payload_size=v[4], encoded_width=v[5],
                      encoded_height=v[6], display_width=v[7], display_height=v[8], frame_number=v[9],
                      timestamp_ms=v[10], frame_type=v[13], control=v[14], stream_id=v[17],
                      total_slices=v[18], slice_index=v[19], header1_size=v[20], header2_size=v[21])


class PaVEStreamParser:
    """Bytes from the video socket in, whole frames out; ``dropped`` counts what was thrown away."""

    def __init__(self) -> None:
        self._buffer = bytearray()
        self.dropped: Counter[str] = Counter()
        self.frames = 0

    def reset(self) -> None:
        """Forget a partial frame (the connection was closed)."""
        self._buffer.clear()

    def _resync(self) -> None:
        """Skip to the next plausible header; keep a tail that might be the start of one."""
        found = -1
        search_from = 1
        while True:
            i = self._buffer.find(SIGNATURE, search_from)
            if i < 0 or len(self._buffer) - i < _PREFIX.size or _plausible_prefix(self._buffer, i):
                found = i
                break
            search_from = i + 1
        if found < 0:
            keep = len(SIGNATURE) - 1
            del self._buffer[:max(0, len(self._buffer) - keep)]
        else:
            del self._buffer[:found]

    def feed(self, data: bytes) -> list[PaVEFrame]:
        self._buffer += data
        frames: list[PaVEFrame] = []
        while len(self._buffer) >= _PREFIX.size:
            prefix = _plausible_prefix(self._buffer, 0)
            if prefix is None:
                self.dropped["garbage"] += 1
                self._resync()
                continue
            header_size, payload_size = prefix
            if len(self._buffer) < header_size + payload_size:
                break
            payload = bytes(self._buffer[header_size:header_size + payload_size])
            cut = self._next_header_inside(payload)
            if cut is not None:
                # The sender gave up on this frame mid-payload and started the next one.
                self.dropped["truncated"] += 1
                del self._buffer[:header_size + cut]
                continue
            frames.append(PaVEFrame(parse_header(self._buffer), payload))
            self.frames += 1
            del self._buffer[:header_size + payload_size]
        return frames

    @staticmethod
    def _next_header_inside(payload: bytes) -> int | None:
        i = payload.find(SIGNATURE)
        while i >= 0:
            if _plausible_prefix(payload, i) is not None:
                return i
            i = payload.find(SIGNATURE, i + 1)
        return None
