"""F Prime and CCSDS framing: exact bytes, resynchronisation, partial frames, corruption."""

from __future__ import annotations

import pytest

from fprimepy.gds.framing import CcsdsFraming, FprimeFraming, crc16_ccitt, make_framing

SET_MODE_ON = bytes.fromhex("0000 0000 1000 0000 0001".replace(" ", ""))


def test_fprime_frame_matches_the_reference_bytes() -> None:
    # fprime.md §4.2: SET_MODE(ON) as fprime-gds uplinks it
    assert FprimeFraming().frame(SET_MODE_ON) == bytes.fromhex(
        "deadbeef0000000a00000000100000000001" + "81ca0fcd"
    )


def test_fprime_deframer_skips_keepalives_and_garbage_between_frames() -> None:
    framing = FprimeFraming()
    stream = b"sitting well" + framing.frame(b"one") + b"\x00\xde\xad" + framing.frame(b"two")
    assert framing.deframe(stream) == [b"one", b"two"]
    assert framing.discarded == len(b"sitting well") + 3


def test_fprime_deframer_keeps_a_partial_frame_until_the_rest_arrives() -> None:
    framing = FprimeFraming()
    frame = framing.frame(b"payload")
    assert framing.deframe(frame[:5]) == []
    assert framing.deframe(frame[5:11]) == []
    assert framing.deframe(frame[11:]) == [b"payload"]


def test_fprime_deframer_drops_a_frame_with_a_bad_crc_and_finds_the_next() -> None:
    framing = FprimeFraming()
    bad = bytearray(framing.frame(b"bad"))
    bad[-1] ^= 0xFF
    assert framing.deframe(bytes(bad) + framing.frame(b"good")) == [b"good"]


def test_crc16_ccitt_of_the_check_string() -> None:
    assert crc16_ccitt(b"123456789") == 0x29B1


def test_ccsds_uplink_tc_frame_round_trip_past_keepalives() -> None:
    ground, flight = CcsdsFraming("ground"), CcsdsFraming("flight")
    frame = ground.frame(SET_MODE_ON)
    # 5-byte TC header (bypass, SCID 0x44, VCID 1), 6-byte space packet header, packet, CRC-16
    assert frame[:2] == bytes.fromhex("2044")
    assert len(frame) == 5 + 6 + len(SET_MODE_ON) + 2
    assert flight.deframe(b"sitting well" + frame[:7]) == []
    assert flight.deframe(frame[7:] + ground.frame(b"\x00\x00\x00\x00\x01\x00")) == [
        SET_MODE_ON,
        b"\x00\x00\x00\x00\x01\x00",
    ]


def test_ccsds_downlink_uses_fixed_size_tm_frames_with_idle_fill() -> None:
    flight, ground = CcsdsFraming("flight"), CcsdsFraming("ground")
    packets = [b"\x00\x02" + bytes([i]) * 40 for i in range(3)]
    frames = flight.frame_many(packets)
    assert len(frames) == 1024
    assert ground.deframe(frames) == packets


def test_ccsds_downlink_packet_spanning_frames_is_reassembled() -> None:
    flight, ground = CcsdsFraming("flight"), CcsdsFraming("ground")
    big = b"\x00\x01" + bytes(range(256)) * 6  # longer than one frame's data field
    small = b"\x00\x02" + b"x" * 1005  # leaves less than an idle packet's minimum in its frame
    frames = flight.frame(big) + flight.frame(small)
    assert len(frames) % 1024 == 0
    assert ground.deframe(frames[:1500]) == []
    assert ground.deframe(frames[1500:2048]) == [big]
    assert ground.deframe(frames[2048:]) == [small]


def test_unknown_framing_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown framing 'ax25'"):
        make_framing("ax25")
