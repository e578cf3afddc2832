"""Deframing costs time linear in the bytes received, whatever they are (issue #14, item 7).

The work is counted, not timed: every byte given to a CRC routine (``zlib.crc32``,
``binascii.crc_hqx`` or the module's ``crc16_ccitt``) is counted by wrapping them, so the bound
holds on any machine. Crafted streams make every few bytes a candidate frame as long as the framing
allows (F Prime: start words with a length of 4080; CCSDS: TC headers every 4 bytes, TM headers);
checking each candidate by checksumming its whole window made the work ~500 times the input.
"""

from __future__ import annotations

import binascii
import os
import struct
import zlib
from collections.abc import Callable
from typing import Any

import pytest

from fprimepy.gds import framing as framing_module
from fprimepy.gds.framing import CcsdsFraming, FprimeFraming, Framing, crc16_ccitt

#: start word, then a length of 4080: a candidate every 8 bytes, each waiting for 4092 bytes
FPRIME_PATTERN = struct.pack(">II", 0xDEADBEEF, 4080)
#: version 0, SCID 0x44, a length of 1023: a TC frame candidate every 4 bytes (the issue's bytes)
TC_PATTERN = b"\x00\x44\x03\xfe"
#: SCID 0x44 in the TM header bits: a TM frame candidate every 4 bytes
TM_PATTERN = b"\x04\x41\x00\x00"


class _Counting:
    """A stand-in for a module whose CRC function counts the bytes it is given."""

    def __init__(self, module: Any, name: str, counter: list[int]) -> None:
        self._module = module
        self._name = name
        self._counter = counter

    def __getattr__(self, attr: str) -> Any:
        value = getattr(self._module, attr)
        if attr != self._name:
            return value

        def counted(data: Any, *args: Any) -> Any:
            self._counter[0] += len(memoryview(data).cast("B"))
            return value(data, *args)

        return counted


@pytest.fixture
def crc_work(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """``[bytes given to a CRC routine]`` by the deframers from now on."""
    counter = [0]
    monkeypatch.setattr(framing_module, "zlib", _Counting(zlib, "crc32", counter))
    if hasattr(framing_module, "binascii"):
        monkeypatch.setattr(framing_module, "binascii", _Counting(binascii, "crc_hqx", counter))
    original = framing_module.crc16_ccitt

    def counted16(data: bytes | bytearray | memoryview) -> int:
        counter[0] += len(data)
        return original(data)

    monkeypatch.setattr(framing_module, "crc16_ccitt", counted16)
    return counter


def _feed(framing: Framing, data: bytes, chunk: int = 1500) -> list[bytes]:
    packets = []
    for i in range(0, len(data), chunk):
        packets += framing.deframe(data[i : i + chunk])
    return packets


MAKERS: dict[str, tuple[Callable[[], Framing], bytes]] = {
    "fprime": (FprimeFraming, FPRIME_PATTERN),
    "ccsds-tc": (lambda: CcsdsFraming("flight"), TC_PATTERN),
    "ccsds-tm": (lambda: CcsdsFraming("ground"), TM_PATTERN),
}


@pytest.mark.parametrize("kind", sorted(MAKERS))
def test_crafted_candidates_cost_a_few_crc_bytes_per_byte_received(
    kind: str, crc_work: list[int]
) -> None:
    make, pattern = MAKERS[kind]
    _feed(make(), pattern * 3000)  # the shift tables are built once per process: not measured
    work = {}
    for size in (100_000, 400_000):
        crc_work[0] = 0
        framing = make()
        assert _feed(framing, pattern * (size // len(pattern))) == []
        work[size] = crc_work[0]
        # every byte is checksummed a bounded number of times, not once per overlapping candidate
        assert work[size] <= 8 * size, f"{kind}: {work[size] / size:.0f} CRC bytes per byte"
    assert 3.5 <= work[400_000] / work[100_000] <= 4.5  # proportional to the input


def test_a_crafted_stream_fed_byte_by_byte_costs_the_same() -> None:
    framing = FprimeFraming()
    _feed(framing, FPRIME_PATTERN * 2000, chunk=1)
    assert framing.crc_bytes <= 8 * len(FPRIME_PATTERN) * 2000


def test_frames_back_to_back_are_checksummed_once(crc_work: list[int]) -> None:
    sender = FprimeFraming()
    packets = [os.urandom(n) for n in (1, 40, 4095, 300) * 20]
    stream = b"".join(sender.frame(p) for p in packets)
    crc_work[0] = 0
    assert _feed(FprimeFraming(), stream, chunk=999) == packets
    assert crc_work[0] == sum(8 + len(p) for p in packets)


def test_a_real_frame_right_after_a_crafted_candidate_is_still_found() -> None:
    sender = FprimeFraming()
    # a header that claims 4080 bytes, then real frames inside the bytes it claims
    stream = FPRIME_PATTERN + b"".join(sender.frame(bytes([i]) * 30) for i in range(200))
    assert _feed(FprimeFraming(), stream, chunk=7) == [bytes([i]) * 30 for i in range(200)]
    ground = CcsdsFraming("ground")
    tc = TC_PATTERN + b"".join(
        ground.frame(b"\x00\x00\x00\x00" + bytes([i]) * 20) for i in range(60)
    )
    assert _feed(CcsdsFraming("flight"), tc, chunk=5) == [
        b"\x00\x00\x00\x00" + bytes([i]) * 20 for i in range(60)
    ]


def _reference_crc16(data: bytes) -> int:
    """CRC-16-CCITT bit by bit from its definition (poly 0x1021, init 0xFFFF, no reflection)."""
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def _reference_crc32(data: bytes) -> int:
    """CRC-32 (IEEE 802.3, reflected 0xEDB88320, init and final xor 0xFFFFFFFF) bit by bit."""
    crc = 0xFFFFFFFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = (crc >> 1) ^ 0xEDB88320 if crc & 1 else crc >> 1
    return crc ^ 0xFFFFFFFF


def test_the_c_crcs_are_the_variants_of_the_protocols() -> None:
    # the check values of the catalogue: CRC-16/CCITT-FALSE 0x29B1, CRC-32 0xCBF43926
    assert crc16_ccitt(b"123456789") == _reference_crc16(b"123456789") == 0x29B1
    assert zlib.crc32(b"123456789") == _reference_crc32(b"123456789") == 0xCBF43926
    for n in (0, 1, 2, 7, 100, 1021):
        data = os.urandom(n)
        assert crc16_ccitt(data) == _reference_crc16(data)
        assert zlib.crc32(data) == _reference_crc32(data)


@pytest.mark.parametrize("kind", ["fprime", "ccsds-tc", "ccsds-tm"])
def test_every_window_crc_equals_the_direct_one(kind: str) -> None:
    """The windowed CRC (marks and shifts) against the C routine, at every start and length."""
    windows = (
        framing_module._Windows(framing_module._update32, 32, 0xFFFFFFFF)
        if kind == "fprime"
        else framing_module._Windows(framing_module._update16, 16, 0xFFFF)
    )
    buf = bytearray(os.urandom(5000))
    windows.crc(buf, 0, 5000)  # every later window overlaps: the windowed path
    for start, end in [(0, 1), (3, 4), (15, 17), (16, 32), (1, 4100), (7, 4999), (200, 1224)]:
        direct = (
            zlib.crc32(bytes(buf[start:end])) ^ 0xFFFFFFFF
            if kind == "fprime"
            else crc16_ccitt(bytes(buf[start:end]))
        )
        assert windows.crc(buf, start, end) == direct, (start, end)
