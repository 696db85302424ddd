"""Navdata packets built byte by byte from navdata_common.h, parsed; bad ones dropped and counted."""

import struct

import pytest

from lerobot_crash.robots.ardrone.protocol.navdata import (
    DEMO_SIZE,
    NAVDATA_HEADER,
    ControlState,
    Demo,
    DroneState,
    NavdataError,
    NavdataReceiver,
    OptionTag,
    PhysMeasures,
    encode_navdata,
    option_mask,
    parse_navdata,
)


def _packet(state: int, sequence: int, options: bytes, corrupt_checksum: bool = False) -> bytes:
    body = struct.pack("<IIII", NAVDATA_HEADER, state, sequence, 1) + options
    total = sum(body) + (1 if corrupt_checksum else 0)
    return body + struct.pack("<HHI", 0xFFFF, 8, total)


def _demo_option(ctrl_state=(3 << 16), battery=87, theta=-1500.0, phi=2500.0, psi=-90000.0,
                 altitude=1012, vx=820.5, vy=-10.0, vz=3.0) -> bytes:
    body = struct.pack("<IIfffifffI", ctrl_state, battery, theta, phi, psi, altitude, vx, vy, vz, 42)
    body += bytes(36 + 12 + 4 + 4 + 36 + 12)  # the deprecated camera fields
    return struct.pack("<HH", 0, 4 + len(body)) + body


def _phys_option(accs=(15.0, -20.0, -1001.0), gyros=(0.5, -1.0, 12.0)) -> bytes:
    body = struct.pack("<fH3f3fIII", 41.5, 1540, *accs, *gyros, 3300, 2000, 1500)
    return struct.pack("<HH", 3, 4 + len(body)) + body


def _time_option(seconds=12, micros=345678) -> bytes:
    return struct.pack("<HHI", 1, 8, (seconds << 21) | micros)


def test_demo_time_and_phys_measures_parse_in_the_drones_units():
    packet = _packet(DroneState.FLYING | DroneState.NAVDATA_DEMO, 7,
                     _demo_option() + _time_option() + _phys_option())
    navdata = parse_navdata(packet)
    assert navdata.sequence == 7
    assert navdata.state & DroneState.FLYING and navdata.state & DroneState.NAVDATA_DEMO
    demo = navdata.demo
    assert demo.control_state == ControlState.FLYING and demo.battery_pct == 87
    assert (demo.theta_mdeg, demo.phi_mdeg, demo.psi_mdeg) == (-1500.0, 2500.0, -90000.0)
    assert demo.altitude_mm == 1012 and demo.vx_mm_s == pytest.approx(820.5) and demo.frame_index == 42
    assert navdata.time_s == pytest.approx(12.345678)
    assert navdata.phys.accelerometers_mg == pytest.approx((15.0, -20.0, -1001.0))
    assert navdata.phys.gyros_deg_s == pytest.approx((0.5, -1.0, 12.0))
    assert navdata.phys.gyro_temp == 1540


def test_option_sizes_are_the_sdks():
    assert len(_demo_option()) == DEMO_SIZE == 148
    assert len(_phys_option()) == 46


def test_encoder_writes_exactly_the_layout_the_parser_was_tested_on():
    demo = Demo(control_state=3, fly_state=0, battery_pct=87, theta_mdeg=-1500.0, phi_mdeg=2500.0,
                psi_mdeg=-90000.0, altitude_mm=1012, vx_mm_s=820.5, vy_mm_s=-10.0, vz_mm_s=3.0, frame_index=42)
    phys = PhysMeasures(accelerometers_mg=(15.0, -20.0, -1001.0), gyros_deg_s=(0.5, -1.0, 12.0),
                        accs_temp=41.5, gyro_temp=1540, alim3v3=3300, vref_epson=2000, vref_idg=1500)
    encoded = encode_navdata(DroneState.FLYING | DroneState.NAVDATA_DEMO, 7, 1, demo=demo,
                             time_s=12.345678, phys=phys)
    assert encoded == _packet(DroneState.FLYING | DroneState.NAVDATA_DEMO, 7,
                              _demo_option() + _time_option() + _phys_option())


def test_bootstrap_packet_has_only_the_checksum():
    navdata = parse_navdata(_packet(DroneState.NAVDATA_BOOTSTRAP, 1, b""))
    assert navdata.demo is None and navdata.state & DroneState.NAVDATA_BOOTSTRAP


def test_options_the_robot_does_not_read_are_skipped_by_size():
    wifi = struct.pack("<HHI", OptionTag.WIFI, 8, 90)
    navdata = parse_navdata(_packet(0, 3, _demo_option() + wifi + _phys_option()))
    assert navdata.demo is not None and navdata.phys is not None


@pytest.mark.parametrize("packet, reason", [
    (_packet(0, 1, _demo_option(), corrupt_checksum=True), "bad_checksum"),
    (_packet(0, 1, struct.pack("<HHI", 200, 8, 0)), "unknown_option"),
    (_packet(0, 1, _demo_option())[:100], "short"),
    (b"\x88\x77\x66", "short"),
    (struct.pack("<IIII", 0x12345678, 0, 1, 0) + struct.pack("<HHI", 0xFFFF, 8, 0), "bad_header"),
    (_packet(0, 1, struct.pack("<HH", 0, 2)), "short"),  # an option smaller than its own header
])
def test_bad_packets_raise_with_their_reason(packet, reason):
    with pytest.raises(NavdataError) as info:
        parse_navdata(packet)
    assert info.value.reason == reason


def test_receiver_drops_and_counts_and_never_raises():
    receiver = NavdataReceiver()
    good = [_packet(0, seq, _demo_option()) for seq in (1, 2, 3)]
    assert receiver.feed(good[0]) is not None
    assert receiver.feed(_packet(0, 5, _demo_option(), corrupt_checksum=True)) is None
    assert receiver.feed(good[1]) is not None
    assert receiver.feed(good[1]) is None  # duplicate
    assert receiver.feed(good[0]) is None  # backwards
    assert receiver.feed(b"junk") is None
    assert receiver.feed(good[2]) is not None  # as ARDroneLib: the stale packet became the reference
    assert receiver.dropped == {"bad_checksum": 1, "stale": 2, "short": 1}
    assert receiver.received == 3


def test_com_watchdog_restarts_the_sequence():
    receiver = NavdataReceiver()
    receiver.feed(_packet(0, 500, _demo_option()))
    assert receiver.feed(_packet(DroneState.COM_WATCHDOG, 1, _demo_option())) is not None


def test_option_mask_for_demo_mode():
    assert option_mask(OptionTag.DEMO, OptionTag.TIME, OptionTag.PHYS_MEASURES) == 0b1011
