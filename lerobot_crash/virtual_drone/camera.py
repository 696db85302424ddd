"""The virtual drone's video encoder: camera images in, PaVE-framed H.264 out, as the AR.Drone 2.0
streams on TCP 5555 (an IDR with its SPS and PPS first and every ``gop`` frames, P frames between,
no B frames, so a client can decode each frame as it arrives)."""

from __future__ import annotations

import math
from fractions import Fraction

import av
import numpy as np

from lerobot_crash.robots.ardrone.protocol.pave import FrameType, PaVEHeader, encode_frame

# H.264 NAL unit types of the parameter sets.
_NAL_SPS, _NAL_PPS = 7, 8


def _nal_sizes(payload: bytes) -> dict[int, int]:
    """Size (with start code) of the first NAL unit of each type in an Annex-B payload."""
    starts = []
    i = payload.find(b"\x00\x00\x01")
    while i >= 0:
        begin = i - 1 if i > 0 and payload[i - 1] == 0 else i
        starts.append((begin, i + 3))
        i = payload.find(b"\x00\x00\x01", i + 3)
    sizes: dict[int, int] = {}
    for n, (begin, body) in enumerate(starts):
        end = starts[n + 1][0] if n + 1 < len(starts) else len(payload)
        if body < len(payload):
            sizes.setdefault(payload[body] & 0x1F, end - begin)
    return sizes


class H264Encoder:
    """One encoder per video connection: its first frame is an IDR."""

    def __init__(self, width: int, height: int, fps: float, gop: int):
        self.width, self.height = width, height
        codec = av.CodecContext.create("libx264", "w")
        codec.width, codec.height, codec.pix_fmt = width, height, "yuv420p"
        codec.time_base = Fraction(1, 1000)
        codec.framerate = Fraction(fps).limit_denominator(1000)
        codec.options = {"preset": "ultrafast", "tune": "zerolatency",
                         "x264-params": f"keyint={gop}:min-keyint={gop}:scenecut=0:repeat-headers=1:threads=1"}
        self._codec = codec

    def encode(self, image: np.ndarray, frame_number: int, timestamp_ms: int) -> list[bytes]:
        """PaVE frames (header + payload) for one image, (height, width, 3) uint8 RGB."""
        frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(image), format="rgb24").reformat(format="yuv420p")
        frame.pts = timestamp_ms
        out = []
        for packet in self._codec.encode(frame):
            payload = bytes(packet)
            sizes = _nal_sizes(payload) if packet.is_keyframe else {}
            header = PaVEHeader(
                payload_size=len(payload),
                encoded_width=16 * math.ceil(self.width / 16), encoded_height=16 * math.ceil(self.height / 16),
                display_width=self.width, display_height=self.height,
                frame_number=frame_number, timestamp_ms=timestamp_ms & 0xFFFFFFFF,
                frame_type=FrameType.IDR if packet.is_keyframe else FrameType.P,
                header1_size=sizes.get(_NAL_SPS, 0), header2_size=sizes.get(_NAL_PPS, 0))
            out.append(encode_frame(header, payload))
        return out
