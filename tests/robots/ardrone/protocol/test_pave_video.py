"""PaVE framing built byte by byte from video_encapsulation.h, over split and merged TCP reads, and
H.264 decoding of real libx264 frames from an IDR on."""

import struct
from fractions import Fraction

import av
import numpy as np

from lerobot_crash.robots.ardrone.protocol.pave import FrameType, PaVEStreamParser, parse_header
from lerobot_crash.robots.ardrone.protocol.video import H264Decoder


def _pave(payload: bytes, frame_number: int, frame_type: int, header_size: int = 64) -> bytes:
    """signature, version, codec, header_size, payload_size, encoded 640x368, display 640x360,
    frame_number, timestamp, chunks, frame_type, control, stream position, stream_id, slices,
    SPS/PPS sizes, reserved, advertised size, reserved: then zero padding up to header_size."""
    header = struct.pack("<4sBBHIHHHHIIBBBBIIHBBBB2sI12s", b"PaVE", 3, 4, header_size, len(payload),
                         640, 368, 640, 360, frame_number, 33 * frame_number, 1, 0, frame_type, 0, 0, 0,
                         0, 1, 0, 0, 0, b"\0\0", 0, bytes(12))
    return header + bytes(header_size - 64) + payload


def _h264_frames(n: int, width: int = 64, height: int = 48) -> list[tuple[bytes, bool, np.ndarray]]:
    """n frames of a moving gradient, encoded by libx264: (bytes, is_keyframe, source image)."""
    codec = av.CodecContext.create("libx264", "w")
    codec.width, codec.height, codec.pix_fmt = width, height, "yuv420p"
    codec.time_base = Fraction(1, 30)
    codec.options = {"preset": "ultrafast", "tune": "zerolatency", "x264-params": "keyint=5:repeat-headers=1"}
    out = []
    for i in range(n):
        image = np.zeros((height, width, 3), np.uint8)
        image[:, :, 0] = (np.arange(width) * 4 + i * 20) % 256
        image[:, :, 1] = 128
        frame = av.VideoFrame.from_ndarray(image, format="rgb24").reformat(format="yuv420p")
        frame.pts = i
        for packet in codec.encode(frame):
            out.append((bytes(packet), packet.is_keyframe, image))
    return out


def test_header_fields_are_read_from_their_offsets():
    data = _pave(b"\x00\x00\x00\x01abc", frame_number=9, frame_type=FrameType.P)
    header = parse_header(data)
    assert (header.encoded_width, header.encoded_height, header.display_width, header.display_height) == \
        (640, 368, 640, 360)
    assert header.payload_size == 7 and header.frame_number == 9 and header.frame_type == FrameType.P
    assert header.timestamp_ms == 297 and header.header_size == 64


def test_frames_split_across_reads_and_merged_in_one_read():
    stream = b"".join(_pave(bytes([i]) * (100 + i), i, FrameType.P) for i in range(5))
    parser = PaVEStreamParser()
    frames = []
    for start in range(0, len(stream), 37):  # reads that cut headers and payloads anywhere
        frames += parser.feed(stream[start:start + 37])
    assert [f.header.frame_number for f in frames] == [0, 1, 2, 3, 4]
    assert [f.payload for f in frames] == [bytes([i]) * (100 + i) for i in range(5)]
    merged = PaVEStreamParser().feed(stream)  # all five in one read
    assert [f.payload for f in merged] == [f.payload for f in frames]


def test_a_longer_header_is_skipped_by_its_size():
    frames = PaVEStreamParser().feed(_pave(b"xyz", 1, FrameType.IDR, header_size=76) + _pave(b"uv", 2, FrameType.P))
    assert [f.payload for f in frames] == [b"xyz", b"uv"]


def test_garbage_before_a_header_is_skipped_and_counted():
    parser = PaVEStreamParser()
    frames = parser.feed(b"\x17junkPaV" + _pave(b"ok", 1, FrameType.P))
    assert [f.payload for f in frames] == [b"ok"] and parser.dropped["garbage"] >= 1


def test_a_truncated_frame_is_dropped_and_the_next_one_kept():
    whole = _pave(b"A" * 500, 1, FrameType.P)
    truncated = whole[:64 + 200]  # the sender gave up 300 bytes short
    parser = PaVEStreamParser()
    frames = parser.feed(truncated + _pave(b"B" * 400, 2, FrameType.P) + _pave(b"C" * 30, 3, FrameType.P))
    frames += parser.feed(_pave(b"D" * 300, 4, FrameType.P))
    assert [f.header.frame_number for f in frames] == [2, 3, 4]
    assert parser.dropped["truncated"] == 1


def test_decoder_starts_at_an_idr_and_returns_rgb_at_the_asked_size():
    encoded = _h264_frames(12)
    assert encoded[0][1] and not encoded[1][1]
    chunks = [_pave(data, i, FrameType.IDR if key else FrameType.P) for i, (data, key, _) in enumerate(encoded)]
    decoder = H264Decoder(64, 48)
    images = []
    # Start in the middle of a GOP, as a client that connects late would.
    for frame in PaVEStreamParser().feed(b"".join(chunks[2:])):
        image = decoder.decode(frame)
        if image is not None:
            images.append((frame.header.frame_number, image))
    assert decoder.dropped["before_idr"] == 3  # frames 2, 3, 4 wait for the IDR at 5
    assert images[0][0] == 5 and len(images) == 7
    number, image = images[0]
    assert image.shape == (48, 64, 3) and image.dtype == np.uint8
    source = encoded[number][2]
    assert np.abs(image.astype(int) - source.astype(int)).mean() < 8  # lossy, but the same picture
    resized = H264Decoder(32, 24)
    first_idr = PaVEStreamParser().feed(chunks[0])[0]
    assert resized.decode(first_idr).shape == (24, 32, 3)


def test_undecodable_payload_is_dropped_and_decoding_waits_for_the_next_idr():
    encoded = _h264_frames(6)
    decoder = H264Decoder(64, 48)
    frames = PaVEStreamParser().feed(b"".join(
        _pave(data, i, FrameType.IDR if key else FrameType.P) for i, (data, key, _) in enumerate(encoded)))
    assert decoder.decode(frames[0]) is not None
    broken = type(frames[1])(frames[1].header, b"\x00\x00\x00\x01" + bytes([0x65]) + b"\xff" * 50)
    assert decoder.decode(broken) is None
    later = [decoder.decode(f) is not None for f in frames[2:]]
    assert later == [False, False, False, True]  # frames 2-4 reference the lost one; 5 is an IDR
    assert decoder.dropped == {"undecodable": 1, "before_idr": 3}


def test_decoder_has_no_frame_of_delay():
    encoded = _h264_frames(3)
    decoder = H264Decoder(64, 48)
    frames = PaVEStreamParser().feed(b"".join(_pave(d, i, 1 if k else 3) for i, (d, k, _) in enumerate(encoded)))
    assert all(decoder.decode(f) is not None for f in frames)
