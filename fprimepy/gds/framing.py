"""Framing of F Prime packets on a byte stream: F Prime's own framing and CCSDS.

``fprime`` (``Svc/FprimeProtocol``, fprime-gds ``common/communication/framing.py``)::

    | U32 0xDEADBEEF | U32 payload length | payload | U32 CRC32 of everything before |

The deframer resynchronises one byte at a time past anything that is not a valid frame, such as
the unframed keep-alive bytes ``b"sitting well"`` fprime-gds writes every 0.5 s.

``ccsds`` (fprime-gds's default ``space-packet-space-data-link``): uplink is one TC Transfer Frame
per Space Packet (5-byte header, bypass, SCID, VCID, length - 1; CRC-16-CCITT trailer); downlink is
fixed-size TM Transfer Frames (6-byte header with the First Header Pointer, CRC-16 trailer) whose
data fields carry TM Space Packets back to back, filled with idle packets (APID 0x7FF). The APID of
each Space Packet is the F Prime packet descriptor. ``role="flight"`` deframes TC and frames TM (a
deployment); ``role="ground"`` does the opposite (a ground system, and the tests).

Deframing takes time linear in the bytes received, whatever they are. The CRCs are computed in C
(``zlib.crc32`` is F Prime's CRC-32, ``binascii.crc_hqx`` with 0xFFFF the CRC-16-CCITT), and a
candidate frame is checked without checksumming its bytes again: the CRC of any window of the
stream comes from the CRC registers kept at every 16th byte (:class:`_Windows`), so a stream of
fake headers (start words with a length of 4080, TC headers every 4 bytes) costs a few CRC bytes per
byte received rather than a whole frame's worth for every candidate. ``crc_bytes`` counts the bytes
given to a CRC routine.
"""

from __future__ import annotations

import binascii
import functools
import re
import struct
import zlib
from collections.abc import Callable, Iterable
from typing import Literal, Protocol

__all__ = (
    "FPRIME_START_WORD",
    "CcsdsFraming",
    "FprimeFraming",
    "Framing",
    "crc16_ccitt",
    "make_framing",
)

FPRIME_START_WORD = 0xDEADBEEF
MAX_FPRIME_PAYLOAD = 4096  # fprime-gds rejects a length >= 4096


class Framing(Protocol):
    """Frames outgoing packets and deframes incoming bytes (keeping partial frames between calls)."""

    name: str
    discarded: int

    def frame(self, packet: bytes) -> bytes:
        """``packet`` framed, ready to write."""

    def frame_many(self, packets: list[bytes]) -> bytes:
        """Several packets framed together (CCSDS packs them into as few TM frames as fit)."""

    def deframe(self, data: bytes) -> list[bytes]:
        """Add ``data`` from the stream; return every complete packet now available."""


_STEP = 16  # a CRC register is kept at every _STEP-th byte of a stream

Update = Callable[[bytes | bytearray | memoryview, int], int]
"""The raw CRC register after ``data`` from ``register`` (no initial value, no final xor)."""


def _update32(data: bytes | bytearray | memoryview, register: int) -> int:
    # zlib.crc32 starts from the complement of its argument and complements its result
    return zlib.crc32(data, register ^ 0xFFFFFFFF) ^ 0xFFFFFFFF


def _update16(data: bytes | bytearray | memoryview, register: int) -> int:
    return binascii.crc_hqx(data, register)


_DIGIT = 64  # a shift by any length is composed of one tabulated shift per base-64 digit


@functools.cache
def _shift_tables(update: Update, width: int, length: int) -> tuple[tuple[int, ...], ...]:
    """Byte tables of the linear map "run ``length`` zero bytes through the register".

    The raw register is linear in its start value, so the map is known from the images of the
    ``width`` unit vectors. Only lengths ``d * 64**i`` are tabulated (:meth:`_Windows._plan`).
    """
    zeros = bytes(length)
    basis = [update(zeros, 1 << bit) for bit in range(width)]
    tables = []
    for byte in range(width // 8):
        table = [0] * 256
        for x in range(1, 256):
            low = x & -x
            table[x] = table[x ^ low] ^ basis[8 * byte + low.bit_length() - 1]
        tables.append(tuple(table))
    return tuple(tables)


class _Windows:
    """The CRC of any window of a byte buffer that grows at its end and is consumed at its start,
    in time independent of the window's length.

    A window whose bytes were never checksummed is checksummed directly (frames back to back cost
    one pass). A window that overlaps an earlier one (a resynchronisation after a bad frame) is not
    checksummed again: ``marks[j]`` is the raw register (from any start value) over the buffer up
    to index ``j * _STEP``, and the raw register over ``buf[p:q]`` from 0 is
    ``R(q) ^ shift(R(p), q - p)``, ``R(i)`` coming from the mark below ``i`` and fewer than
    ``_STEP`` bytes. Each byte is so given to the CRC routine at most once directly, once for the
    marks, and fewer than ``2 * _STEP`` times per window that overlaps it.
    """

    def __init__(self, update: Update, width: int, initial: int) -> None:
        self._update = update
        self._width = width
        self._initial = initial
        self._marks = [0]
        self._fresh = 0  # the bytes from here on were never checksummed in a window
        self._plans: dict[int, tuple[tuple[tuple[int, ...], ...], ...]] = {}
        self.crc_bytes = 0

    def _plan(self, length: int) -> tuple[tuple[tuple[int, ...], ...], ...]:
        """The tables that shift a register by ``length`` bytes, one per base-64 digit."""
        plan = self._plans.get(length)
        if plan is None:
            steps = []
            scale = 1
            rest = length
            while rest:
                if rest % _DIGIT:
                    steps.append(_shift_tables(self._update, self._width, rest % _DIGIT * scale))
                rest //= _DIGIT
                scale *= _DIGIT
            plan = tuple(steps)
            if len(self._plans) >= 8192:
                self._plans.clear()
            self._plans[length] = plan
        return plan

    def _extend(self, buf: bytearray, j: int) -> None:
        """Marks up to ``marks[j]``."""
        marks = self._marks
        update = self._update
        while len(marks) <= j:
            k = len(marks) - 1
            marks.append(update(buf[k * _STEP : (k + 1) * _STEP], marks[k]))
            self.crc_bytes += _STEP

    def crc(self, buf: bytearray, start: int, end: int) -> int:
        """The CRC of ``buf[start:end]`` (initial value applied; no final xor)."""
        if start >= self._fresh:
            self._fresh = end
            self.crc_bytes += end - start
            with memoryview(buf) as view:
                return self._update(view[start:end], self._initial)
        marks = self._marks
        last, rest = divmod(end, _STEP)
        if len(marks) <= last:
            self._extend(buf, last)
        update = self._update
        first, head = divmod(start, _STEP)
        register = update(buf[first * _STEP : start], marks[first]) if head else marks[first]
        after = update(buf[last * _STEP : end], marks[last]) if rest else marks[last]
        self.crc_bytes += head + rest
        register ^= self._initial
        if self._width == 32:
            for t0, t1, t2, t3 in self._plan(end - start):
                register = (
                    t0[register & 0xFF]
                    ^ t1[register >> 8 & 0xFF]
                    ^ t2[register >> 16 & 0xFF]
                    ^ t3[register >> 24]
                )
        else:
            for t0, t1 in self._plan(end - start):
                register = t0[register & 0xFF] ^ t1[register >> 8]
        return register ^ after

    def consumed(self, buf: bytearray, upto: int) -> int:
        """Drop the bytes of ``buf`` before ``upto`` that no later window needs (a multiple of
        ``_STEP`` of them); returns how many were dropped."""
        drop = upto // _STEP
        if drop:
            # the register at the new start may be any value: it cancels out of every window
            self._marks = self._marks[drop:] or [0]
            self._fresh = max(0, self._fresh - drop * _STEP)
            del buf[: drop * _STEP]
        return drop * _STEP


_FP_HEADER = struct.Struct(">II")
_CRC = struct.Struct(">I")


class FprimeFraming:
    """F Prime framing, the same in both directions."""

    name = "fprime"

    def __init__(self) -> None:
        self._buffer = bytearray()
        self._pos = 0  # where deframing resumes in _buffer
        self._windows = _Windows(_update32, 32, 0xFFFFFFFF)
        self.discarded = 0

    @property
    def crc_bytes(self) -> int:
        """How many bytes deframing has given to the CRC routine so far."""
        return self._windows.crc_bytes

    def frame(self, packet: bytes) -> bytes:
        head = _FP_HEADER.pack(FPRIME_START_WORD, len(packet)) + packet
        return head + _CRC.pack(zlib.crc32(head))

    def frame_many(self, packets: list[bytes]) -> bytes:
        return b"".join(self.frame(p) for p in packets)

    def deframe(self, data: bytes) -> list[bytes]:
        buf = self._buffer
        buf += data
        windows = self._windows
        packets: list[bytes] = []
        pos = self._pos
        end = len(buf)
        while end - pos >= 8:
            start, size = _FP_HEADER.unpack_from(buf, pos)
            if start != FPRIME_START_WORD or size >= MAX_FPRIME_PAYLOAD:
                nxt = buf.find(b"\xde\xad\xbe\xef", pos + 1)
                skip = (nxt if nxt >= 0 else max(pos + 1, end - 3)) - pos
                self.discarded += skip
                pos += skip
                continue
            total = 12 + size
            if end - pos < total:
                break
            (crc,) = _CRC.unpack_from(buf, pos + 8 + size)
            if crc != windows.crc(buf, pos, pos + 8 + size) ^ 0xFFFFFFFF:
                self.discarded += 1
                pos += 1
                continue
            packets.append(bytes(buf[pos + 8 : pos + 8 + size]))
            pos += total
        self._pos = pos - windows.consumed(buf, pos)
        return packets


def crc16_ccitt(data: bytes | bytearray | memoryview) -> int:
    """CRC-16-CCITT: polynomial 0x1021, initial value 0xFFFF, no reflection, no final xor
    (``binascii.crc_hqx``, in C)."""
    return binascii.crc_hqx(data, 0xFFFF)


def _byte_class(values: Iterable[int]) -> bytes:
    """A regular expression matching one byte of ``values``."""
    return b"[" + b"".join(b"\\x%02x" % v for v in values) + b"]"


IDLE_APID = 0x7FF
_SP_HEADER = struct.Struct(">HHH")
TC_HEADER_SIZE = 5
TM_HEADER_SIZE = 6
FHP_NO_PACKET_START = 0x7FF
FHP_IDLE_ONLY = 0x7FE


class CcsdsFraming:
    """CCSDS TC/TM Space Data Link frames carrying Space Packets (fprime-gds 4.4.1's default)."""

    name = "ccsds"

    def __init__(
        self,
        role: Literal["flight", "ground"] = "flight",
        *,
        scid: int = 0x44,
        vcid: int = 1,
        frame_size: int = 1024,
    ) -> None:
        self.role = role
        self.scid, self.vcid, self.frame_size = scid & 0x3FF, vcid & 0x3F, frame_size
        self.discarded = 0
        self._buffer = bytearray()
        self._pos = 0  # where deframing resumes in _buffer
        self._windows = _Windows(_update16, 16, 0xFFFF)
        # the first two bytes of a TC frame header (version 0, our SCID) and of a TM one (our SCID),
        # so that resynchronising skips in C to the next place a header can start
        high, low = self.scid >> 8, self.scid & 0xFF
        self._tc_start = re.compile(
            _byte_class(b for b in range(64) if b & 0x03 == high) + _byte_class([low])
        )
        self._tm_start = re.compile(
            _byte_class(b for b in range(256) if b & 0x3F == self.scid >> 4)
            + _byte_class(b for b in range(256) if b >> 4 == self.scid & 0x0F)
        )
        self._seq: dict[int, int] = {}
        self._mc_count = 0
        self._vc_count = 0
        self._tm_stream = bytearray()  # ground side: the data fields of the TM frames, joined
        self._tm_synced = False

    # ------------------------------------------------------------------ Space Packets
    def _space_packet(self, packet: bytes, *, telecommand: bool) -> bytes:
        apid = struct.unpack_from(">H", packet)[0] & 0x7FF if len(packet) >= 2 else 0
        seq = self._seq.get(apid, 0)
        self._seq[apid] = (seq + 1) % 16384
        word1 = (int(telecommand) << 12) | apid
        word2 = (0b11 << 14) | seq  # unsegmented
        return _SP_HEADER.pack(word1, word2, len(packet) - 1) + packet

    # ------------------------------------------------------------------ framing
    def frame(self, packet: bytes) -> bytes:
        return self.frame_many([packet])

    def frame_many(self, packets: list[bytes]) -> bytes:
        if self.role == "ground":
            return b"".join(
                self._tc_frame(self._space_packet(p, telecommand=True)) for p in packets
            )
        return self._tm_frames([self._space_packet(p, telecommand=False) for p in packets])

    def _tc_frame(self, space_packet: bytes) -> bytes:
        length = len(space_packet) + TC_HEADER_SIZE + 2 - 1
        if length >= 1023:
            raise ValueError(f"packet of {len(space_packet)} bytes is too long for a TC frame")
        header = struct.pack(">HHB", (1 << 13) | self.scid, (self.vcid << 10) | (length & 0x3FF), 0)
        body = header + space_packet
        return body + struct.pack(">H", crc16_ccitt(body))

    def _tm_frames(self, space_packets: list[bytes]) -> bytes:
        capacity = self.frame_size - TM_HEADER_SIZE - 2
        stream = bytearray()
        starts: list[int] = []
        for sp in space_packets:
            starts.append(len(stream))
            stream += sp
        rest = -len(stream) % capacity
        if rest:
            idle = rest if rest >= 7 else rest + capacity
            starts.append(len(stream))
            stream += _SP_HEADER.pack(IDLE_APID, 0b11 << 14, idle - 7) + bytes(idle - 6)
        frames = bytearray()
        for offset in range(0, len(stream), capacity):
            first = next((s - offset for s in starts if offset <= s < offset + capacity), None)
            fhp = FHP_NO_PACKET_START if first is None else first
            header = struct.pack(
                ">HBBH",
                (self.scid << 4) | (self.vcid << 1),
                self._mc_count,
                self._vc_count,
                fhp & 0x7FF,
            )
            self._mc_count = (self._mc_count + 1) % 256
            self._vc_count = (self._vc_count + 1) % 256
            body = header + stream[offset : offset + capacity]
            frames += body + struct.pack(">H", crc16_ccitt(body))
        return bytes(frames)

    # ------------------------------------------------------------------ deframing
    @property
    def crc_bytes(self) -> int:
        """How many bytes deframing has given to the CRC routine so far."""
        return self._windows.crc_bytes

    def deframe(self, data: bytes) -> list[bytes]:
        self._buffer += data
        if self.role == "flight":
            return self._deframe_tc()
        return self._deframe_tm()

    def _skip_to(self, pattern: re.Pattern[bytes], pos: int, keep: int) -> int:
        """The next position at or after ``pos`` where ``pattern`` matches; past the end, the
        position that keeps the last ``keep`` bytes (a header may be starting there)."""
        buf = self._buffer
        found = pattern.search(buf, pos)
        nxt = found.start() if found is not None else max(pos, len(buf) - keep)
        self.discarded += nxt - pos
        return nxt

    def _deframe_tc(self) -> list[bytes]:
        buf = self._buffer
        windows = self._windows
        packets: list[bytes] = []
        pos = self._pos
        while len(buf) - pos >= TC_HEADER_SIZE:
            pos = self._skip_to(self._tc_start, pos, TC_HEADER_SIZE - 1)
            if len(buf) - pos < TC_HEADER_SIZE:
                break
            word1, word2 = struct.unpack_from(">HH", buf, pos)
            length = (word2 & 0x3FF) + 1
            if word1 >> 14 != 0 or word1 & 0x3FF != self.scid or length < TC_HEADER_SIZE + 2 + 7:
                pos += 1
                self.discarded += 1
                continue
            if len(buf) - pos < length:
                break
            (crc,) = struct.unpack_from(">H", buf, pos + length - 2)
            if crc != windows.crc(buf, pos, pos + length - 2):
                pos += 1
                self.discarded += 1
                continue
            sp = bytes(buf[pos + TC_HEADER_SIZE : pos + length - 2])
            _, _, data_length = _SP_HEADER.unpack_from(sp)
            packets.append(sp[6 : 6 + data_length + 1])
            pos += length
        self._pos = pos - windows.consumed(buf, pos)
        return packets

    def _deframe_tm(self) -> list[bytes]:
        buf = self._buffer
        windows = self._windows
        size = self.frame_size
        pos = self._pos
        while len(buf) - pos >= size:
            pos = self._skip_to(self._tm_start, pos, size - 1)
            if len(buf) - pos < size:
                break
            (word1,) = struct.unpack_from(">H", buf, pos)
            (crc,) = struct.unpack_from(">H", buf, pos + size - 2)
            if (word1 >> 4) & 0x3FF != self.scid or crc != windows.crc(buf, pos, pos + size - 2):
                pos += 1
                self.discarded += 1
                continue
            (status,) = struct.unpack_from(">H", buf, pos + 4)
            fhp = status & 0x7FF
            field = buf[pos + TM_HEADER_SIZE : pos + size - 2]
            pos += size
            if not self._tm_synced:
                if fhp in (FHP_NO_PACKET_START, FHP_IDLE_ONLY):
                    continue
                field = field[fhp:]
                self._tm_synced = True
            self._tm_stream += field
        self._pos = pos - windows.consumed(buf, pos)
        return self._split_space_packets()

    def _split_space_packets(self) -> list[bytes]:
        stream = self._tm_stream
        packets: list[bytes] = []
        pos = 0
        while len(stream) - pos >= 6:
            word1, _, data_length = _SP_HEADER.unpack_from(stream, pos)
            total = 6 + data_length + 1
            if len(stream) - pos < total:
                break
            if word1 & 0x7FF != IDLE_APID:
                packets.append(bytes(stream[pos + 6 : pos + total]))
            pos += total
        del stream[:pos]
        return packets


def make_framing(name: str, role: Literal["flight", "ground"] = "flight") -> Framing:
    """``"fprime"`` or ``"ccsds"`` framing for a deployment (``flight``) or a ground system.

    Raises:
        ValueError: for another name.
    """
    if name == "fprime":
        return FprimeFraming()
    if name == "ccsds":
        return CcsdsFraming(role)
    raise ValueError(f"unknown framing {name!r}; expected 'fprime' or 'ccsds'")
