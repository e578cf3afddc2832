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
"""

from __future__ import annotations

import struct
import zlib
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


_FP_HEADER = struct.Struct(">II")
_CRC = struct.Struct(">I")


class FprimeFraming:
    """F Prime framing, the same in both directions."""

    name = "fprime"

    def __init__(self) -> None:
        self._buffer = bytearray()
        self.discarded = 0

    def frame(self, packet: bytes) -> bytes:
        head = _FP_HEADER.pack(FPRIME_START_WORD, len(packet)) + packet
        return head + _CRC.pack(zlib.crc32(head))

    def frame_many(self, packets: list[bytes]) -> bytes:
        return b"".join(self.frame(p) for p in packets)

    def deframe(self, data: bytes) -> list[bytes]:
        buf = self._buffer
        buf += data
        packets: list[bytes] = []
        pos = 0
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
            if crc != zlib.crc32(memoryview(buf)[pos : pos + 8 + size]):
                self.discarded += 1
                pos += 1
                continue
            packets.append(bytes(buf[pos + 8 : pos + 8 + size]))
            pos += total
        del buf[:pos]
        return packets


def _crc16_table() -> list[int]:
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
        table.append(crc & 0xFFFF)
    return table


_CRC16 = _crc16_table()


def crc16_ccitt(data: bytes | bytearray | memoryview) -> int:
    """CRC-16-CCITT: polynomial 0x1021, initial value 0xFFFF, no reflection, no final xor."""
    crc = 0xFFFF
    table = _CRC16
    for b in bytes(data):
        crc = ((crc << 8) & 0xFFFF) ^ table[(crc >> 8) ^ b]
    return crc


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
    def deframe(self, data: bytes) -> list[bytes]:
        self._buffer += data
        if self.role == "flight":
            return self._deframe_tc()
        return self._deframe_tm()

    def _deframe_tc(self) -> list[bytes]:
        buf = self._buffer
        packets: list[bytes] = []
        pos = 0
        while len(buf) - pos >= TC_HEADER_SIZE:
            word1, word2 = struct.unpack_from(">HH", buf, pos)
            length = (word2 & 0x3FF) + 1
            if word1 >> 14 != 0 or word1 & 0x3FF != self.scid or length < TC_HEADER_SIZE + 2 + 7:
                pos += 1
                self.discarded += 1
                continue
            if len(buf) - pos < length:
                break
            body = bytes(buf[pos : pos + length - 2])
            (crc,) = struct.unpack_from(">H", buf, pos + length - 2)
            if crc != crc16_ccitt(body):
                pos += 1
                self.discarded += 1
                continue
            sp = body[TC_HEADER_SIZE:]
            _, _, data_length = _SP_HEADER.unpack_from(sp)
            packets.append(sp[6 : 6 + data_length + 1])
            pos += length
        del buf[:pos]
        return packets

    def _deframe_tm(self) -> list[bytes]:
        buf = self._buffer
        size = self.frame_size
        pos = 0
        while len(buf) - pos >= size:
            (word1,) = struct.unpack_from(">H", buf, pos)
            (crc,) = struct.unpack_from(">H", buf, pos + size - 2)
            if (word1 >> 4) & 0x3FF != self.scid or crc != crc16_ccitt(
                memoryview(buf)[pos : pos + size - 2]
            ):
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
        del buf[:pos]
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
