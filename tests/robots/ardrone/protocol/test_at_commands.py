"""AT commands, byte for byte as ARDroneLib and the client libraries write them."""

import pytest

from lerobot_crash.robots.ardrone.protocol import at_commands as at


def test_floats_travel_as_the_int32_of_their_ieee754_bits():
    assert at.float_to_int32(-0.8) == -1085485875
    assert at.float_to_int32(0.5) == 1056964608
    assert at.float_to_int32(0.0) == 0
    assert at.int32_to_float(-1085485875) == pytest.approx(-0.8)


def test_ref_land_takeoff_and_emergency_bits():
    assert at.ref(takeoff=False).encode(1) == b"AT*REF=1,290717696\r"  # 0x11540000: bits 18 20 22 24 28
    assert at.ref(takeoff=True).encode(2) == b"AT*REF=2,290718208\r"  # + bit 9
    assert at.ref(takeoff=False, emergency=True).encode(3) == b"AT*REF=3,290717952\r"  # + bit 8


def test_pcmd_progressive_flag_and_float_arguments():
    assert at.pcmd(-0.8, 0.5, 0.0, 0.5).encode(7) == b"AT*PCMD=7,1,-1085485875,1056964608,0,1056964608\r"


def test_a_zero_pcmd_is_the_hover_flag():
    assert at.pcmd(0.0, 0.0, 0.0, 0.0).encode(8) == b"AT*PCMD=8,0,0,0,0,0\r"
    assert at.hover().encode(8) == b"AT*PCMD=8,0,0,0,0,0\r"


def test_pcmd_outside_unit_range_is_refused():
    with pytest.raises(at.ATCommandError, match=r"\[-1, 1\]"):
        at.pcmd(1.5, 0.0, 0.0, 0.0)


def test_configuration_and_control_commands():
    assert at.config("general:navdata_demo", "TRUE").encode(4) == b'AT*CONFIG=4,"general:navdata_demo","TRUE"\r'
    assert at.config_ids("0a1b2c3d", "11111111", "22222222").encode(5) == \
        b'AT*CONFIG_IDS=5,"0a1b2c3d","11111111","22222222"\r'
    assert at.ctrl(at.CTRL_ACK).encode(6) == b"AT*CTRL=6,5,0\r"
    assert at.ctrl(at.CTRL_GET_CONFIG).encode(6) == b"AT*CTRL=6,4,0\r"
    assert at.ftrim().encode(9) == b"AT*FTRIM=9\r"
    assert at.comwdg().encode(10) == b"AT*COMWDG=10\r"
    assert at.calib(0).encode(11) == b"AT*CALIB=11,0\r"


def test_config_strings_cannot_break_the_command():
    with pytest.raises(at.ATCommandError, match="quotes"):
        at.config("video:video_channel", 'a"b')


def test_sequence_starts_at_one_and_datagrams_stay_under_1024_bytes():
    sequencer = at.CommandSequencer()
    commands = [at.config("custom:long_key", "x" * 200) for _ in range(12)]
    datagrams = sequencer.pack(commands)
    assert datagrams[0].startswith(b'AT*CONFIG=1,"custom:long_key"')
    assert len(datagrams) > 1 and all(len(d) <= 1024 for d in datagrams)
    parsed = [c for d in datagrams for c in at.parse_datagram(d)[0]]
    assert [c.sequence for c in parsed] == list(range(1, 13))


def test_one_command_over_1024_bytes_is_refused():
    with pytest.raises(at.ATCommandError, match="1024"):
        at.CommandSequencer().pack([at.config("custom:key", "x" * 1100)])


def test_several_commands_in_one_datagram_parse_back():
    datagram = at.ref(takeoff=True).encode(3) + at.pcmd(0.0, -0.8, 0.5, 0.0).encode(4) \
        + b'AT*CONFIG=5,"leds:leds_anim","3,1073741824,2"\r' + b"AT*FTRIM=6,\r"
    commands, malformed = at.parse_datagram(datagram)
    assert malformed == 0
    assert [(c.name, c.sequence) for c in commands] == [("REF", 3), ("PCMD", 4), ("CONFIG", 5), ("FTRIM", 6)]
    assert commands[0].int_arg(0) & at.REF_TAKEOFF
    assert commands[1].int_arg(0) == at.PCMD_PROGRESSIVE
    assert commands[1].float_arg(2) == pytest.approx(-0.8)
    assert commands[2].args == ("leds:leds_anim", "3,1073741824,2")  # a comma inside a string
    assert commands[3].args == ()  # the SDK's trailing comma


def test_malformed_pieces_are_skipped_and_counted_and_oversized_datagrams_rejected():
    commands, malformed = at.parse_datagram(b"AT*REF=1,290717696\rgarbage\rAT*PCMD=x,0\r")
    assert [c.name for c in commands] == ["REF"] and malformed == 2
    assert at.parse_datagram(b"AT*REF=1,290717696\r" * 60) == ([], 1)
