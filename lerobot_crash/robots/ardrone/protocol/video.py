"""H.264 frames out of PaVE into RGB images, with PyAV.

Decoding starts at an IDR frame (the first frame of a connection, or after a lost or broken one):
P frames before it would reference pictures the decoder never saw. A frame the decoder rejects is
dropped and counted, and decoding waits for the next IDR.
"""

from __future__ import annotations

from collections import Counter

import av
import numpy as np

from lerobot_crash.robots.ardrone.protocol.pave import FrameType, PaVEFrame


class H264Decoder:
    """PaVE frames in, (height, width, 3) uint8 RGB images out at the size asked for."""

    def __init__(self, width: int, height: int):
        self.width = width
        self.height = height
        self.dropped: Counter[str] = Counter()
        self.decoded = 0
        self.reset()

    def reset(self) -> None:
        self._codec = av.CodecContext.create("h264", "r")
        self._waiting_for_idr = True

    def decode(self, frame: PaVEFrame) -> np.ndarray | None:
        """The picture of ``frame``, or None (skipped before an IDR, or not decodable)."""
        if self._waiting_for_idr:
            if frame.header.frame_type != FrameType.IDR:
                self.dropped["before_idr"] += 1
                return None
            self._waiting_for_idr = False
        try:
            pictures = self._codec.decode(av.Packet(frame.payload))
        except av.FFmpegError:
            self.dropped["undecodable"] += 1
            self.reset()
            return None
        if not pictures:
            return None
        self.decoded += 1
        picture = pictures[-1]
        if picture.width == self.width and picture.height == self.height:
            return picture.to_ndarray(format="rgb24")
        return picture.to_ndarray(format="rgb24", width=self.width, height=self.height)
