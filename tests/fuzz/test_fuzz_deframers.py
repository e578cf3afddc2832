"""Fuzzing both deframers: streams of frames, garbage, crafted headers and damaged frames, cut into
any chunks, give exactly the packets of a plain reference deframer (one that checks every
candidate from scratch), never an exception, never a hang, and a bounded CRC work per byte."""

from __future__ import annotations

import struct
import zlib
from collections.abc import Callable

from hypothesis import given
from hypothesis import strategies as st

from fprimepy.gds.framing import (
    FPRIME_START_WORD,
    IDLE_APID,
    MAX_FPRIME_PAYLOAD,
    TC_HEADER_SIZE,
    CcsdsFraming,
    FprimeFraming,
    Framing,
)
from tests.fuzz.budget import bounded, fuzz

#: CRC bytes a deframer may spend per byte received (see fprimepy.gds.framing._Windows)
WORK_PER_BYTE = 34


def _crc16(data: bytes) -> int:
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def reference_fprime(data: bytes) -> list[bytes]:
    packets, pos = [], 0
    while len(data) - pos >= 8:
        start, size = struct.unpack_from(">II", data, pos)
        if start != FPRIME_START_WORD or size >= MAX_FPRIME_PAYLOAD:
            pos += 1
            continue
        if len(data) - pos < 12 + size:
            break
        (crc,) = struct.unpack_from(">I", data, pos + 8 + size)
        if crc != zlib.crc32(data[pos : pos + 8 + size]):
            pos += 1
            continue
        packets.append(data[pos + 8 : pos + 8 + size])
        pos += 12 + size
    return packets


def reference_tc(data: bytes, scid: int = 0x44) -> list[bytes]:
    packets, pos = [], 0
    while len(data) - pos >= TC_HEADER_SIZE:
        word1, word2 = struct.unpack_from(">HH", data, pos)
        length = (word2 & 0x3FF) + 1
        if word1 >> 14 or word1 & 0x3FF != scid or length < TC_HEADER_SIZE + 2 + 7:
            pos += 1
            continue
        if len(data) - pos < length:
            break
        (crc,) = struct.unpack_from(">H", data, pos + length - 2)
        if crc != _crc16(data[pos : pos + length - 2]):
            pos += 1
            continue
        space_packet = data[pos + TC_HEADER_SIZE : pos + length - 2]
        (data_length,) = struct.unpack_from(">H", space_packet, 4)
        packets.append(space_packet[6 : 6 + data_length + 1])
        pos += length
    return packets


def reference_tm(data: bytes, scid: int = 0x44, size: int = 1024) -> list[bytes]:
    stream, synced, pos = b"", False, 0
    while len(data) - pos >= size:
        (word1,) = struct.unpack_from(">H", data, pos)
        (crc,) = struct.unpack_from(">H", data, pos + size - 2)
        if (word1 >> 4) & 0x3FF != scid or crc != _crc16(data[pos : pos + size - 2]):
            pos += 1
            continue
        fhp = struct.unpack_from(">H", data, pos + 4)[0] & 0x7FF
        field = data[pos + 6 : pos + size - 2]
        pos += size
        if not synced:
            if fhp in (0x7FF, 0x7FE):
                continue
            field, synced = field[fhp:], True
        stream += field
    packets, at = [], 0
    while len(stream) - at >= 6:
        word1, _, data_length = struct.unpack_from(">HHH", stream, at)
        total = 6 + data_length + 1
        if len(stream) - at < total:
            break
        if word1 & 0x7FF != IDLE_APID:
            packets.append(stream[at + 6 : at + total])
        at += total
    return packets


def _piece(kind: str, payload: bytes, junk: int) -> bytes:
    """One piece of a stream: a frame, a damaged or cut frame, a crafted header, or garbage."""
    sender: Framing = FprimeFraming() if kind == "fprime" else CcsdsFraming("ground")
    if kind == "tm":
        sender = CcsdsFraming("flight")
    packet = (b"\x00\x00\x00\x01" + payload)[: 1000 if kind == "tc" else 4000]
    frame = bytearray(sender.frame(packet))
    choice = junk % 6
    if choice == 1 and frame:
        frame[junk % len(frame)] ^= 1 + junk % 255  # damaged
    elif choice == 2:
        frame = frame[: junk % len(frame)]  # cut short
    elif choice == 3:
        header = {
            "fprime": struct.pack(">II", FPRIME_START_WORD, junk % 4096),
            "tc": struct.pack(">HH", 0x44, junk & 0x3FF),
            "tm": struct.pack(">H", 0x44 << 4),
        }[kind]
        frame = bytearray(header * (1 + junk % 5))  # crafted headers
    elif choice == 4:
        frame = bytearray(payload[: junk % 50])  # garbage
    return bytes(frame)


REFERENCE: dict[str, Callable[[bytes], list[bytes]]] = {
    "fprime": reference_fprime,
    "tc": reference_tc,
    "tm": reference_tm,
}
RECEIVER: dict[str, Callable[[], FprimeFraming | CcsdsFraming]] = {
    "fprime": FprimeFraming,
    "tc": lambda: CcsdsFraming("flight"),
    "tm": lambda: CcsdsFraming("ground"),
}
PIECES = st.lists(st.tuples(st.binary(max_size=120), st.integers(0, 10**6)), max_size=12)
CHUNKS = st.lists(st.integers(min_value=1, max_value=2000), min_size=1, max_size=20)


def _check(kind: str, pieces: list[tuple[bytes, int]], chunks: list[int]) -> None:
    stream = b"".join(_piece(kind, payload, junk) for payload, junk in pieces)
    receiver = RECEIVER[kind]()
    got: list[bytes] = []
    with bounded(30):
        pos, i = 0, 0
        while pos < len(stream):
            size = chunks[i % len(chunks)]
            got += receiver.deframe(stream[pos : pos + size])
            pos, i = pos + size, i + 1
    assert got == REFERENCE[kind](stream)
    assert receiver.crc_bytes <= WORK_PER_BYTE * len(stream) + 64


@fuzz
@given(PIECES, CHUNKS)
def test_fprime_deframer_matches_the_reference(
    pieces: list[tuple[bytes, int]], chunks: list[int]
) -> None:
    _check("fprime", pieces, chunks)


@fuzz
@given(PIECES, CHUNKS)
def test_ccsds_tc_deframer_matches_the_reference(
    pieces: list[tuple[bytes, int]], chunks: list[int]
) -> None:
    _check("tc", pieces, chunks)


@fuzz
@given(PIECES, CHUNKS)
def test_ccsds_tm_deframer_matches_the_reference(
    pieces: list[tuple[bytes, int]], chunks: list[int]
) -> None:
    _check("tm", pieces, chunks)


@fuzz
@given(st.binary(max_size=3000), st.sampled_from(sorted(RECEIVER)), CHUNKS)
def test_any_bytes_deframe_like_the_reference(data: bytes, kind: str, chunks: list[int]) -> None:
    receiver = RECEIVER[kind]()
    got: list[bytes] = []
    with bounded(30):
        for i in range(0, len(data), chunks[0]):
            got += receiver.deframe(data[i : i + chunks[0]])
    assert got == REFERENCE[kind](data)
