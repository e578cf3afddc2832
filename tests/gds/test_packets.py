"""Packet payloads and the 11-byte time tag of F Prime v4."""

from __future__ import annotations

import pytest

from fprimepy.core.fw import Time
from fprimepy.gds.packets import (
    CommandPacket,
    EventPacket,
    PacketError,
    RisingTimeTags,
    TelemetryPacket,
    decode_packet,
    encode_command,
    encode_event,
    encode_telemetry,
    encode_time,
)


def test_event_packet_matches_the_reference_bytes() -> None:
    # fprime.md §4.3: LOG, id 0x1000, workstation time, Mode ON
    time = Time(0x1CC9D500 >> 8 | (0x6B << 24), 0x06E4AB, base=2, context=0)
    packet = encode_event(0x1000, time, b"\x00\x00\x00\x01")
    assert packet.hex(" ") == "00 02 00 00 10 00 00 02 00 6b 1c c9 d5 00 06 e4 ab 00 00 00 01"


def test_time_tag_is_eleven_bytes_base_context_seconds_microseconds() -> None:
    assert encode_time(Time(1, 2, base=3, context=4)) == bytes.fromhex(
        "0003 04 00000001 00000002".replace(" ", "")
    )


def test_packets_decode_to_what_was_encoded() -> None:
    t = Time(12, 345_678)
    assert decode_packet(encode_command(0x1202, b"\x00\x00\x00\x07")) == CommandPacket(
        0x1202, b"\x00\x00\x00\x07"
    )
    assert decode_packet(encode_event(0x201, t, b"ab")) == EventPacket(0x201, t, b"ab")
    triple = encode_telemetry(0x300, t, b"\x00\x00\x00\x05")
    assert isinstance(decode_packet(triple), TelemetryPacket)


def test_unhandled_or_short_packets_are_errors() -> None:
    with pytest.raises(PacketError, match="FW_PACKET_FILE is not handled"):
        decode_packet(b"\x00\x03\x00\x00\x00\x00")
    with pytest.raises(PacketError, match="no descriptor"):
        decode_packet(b"\x00")
    with pytest.raises(PacketError, match="time tag truncated"):
        decode_packet(b"\x00\x02\x00\x00\x00\x01\x00")


def test_repeated_time_tags_go_out_a_microsecond_apart_and_later_ones_unchanged() -> None:
    rising = RisingTimeTags()
    t = Time(1_800_000_000, 999_999)
    assert [rising(x) for x in (t, t, t)] == [
        t,
        Time(1_800_000_001, 0),
        Time(1_800_000_001, 1),
    ]
    assert rising(Time(1_800_000_001, 0)) == Time(1_800_000_001, 2)  # inside the borrowed run
    later = Time(1_800_000_005, 0)
    assert rising(later) is later
    earlier = Time(1_800_000_004, 0)  # out of order: fprime-gds sorts it in, it is not moved
    assert rising(earlier) is earlier
    assert rising(later) == Time(1_800_000_005, 1)
    other_base = Time(1_800_000_005, 0, base=1)
    assert rising(other_base) is other_base
