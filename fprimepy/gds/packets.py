"""F Prime ground packets (v4): descriptors, the 11-byte ``Fw::Time``, and the packet payloads.

All big-endian (fprime-gds 4.4.1 ``encoders/cmd_encoder.py``, ``decoders/event_decoder.py``,
``ch_decoder.py``, ``models/serialize/time_type.py``)::

    Command   : [desc=0 : U16][opcode : U32][arg1][arg2]...
    Event     : [desc=2 : U16][event id : U32][Fw::Time][arg1][arg2]...
    Telemetry : [desc=1 : U16]{[chan id : U32][Fw::Time][value]}+
    Fw::Time  : [timeBase : U16][timeContext : U8][seconds : U32][useconds : U32]   (11 bytes)

fprimepy's time tags are ``TB_WORKSTATION_TIME`` (2): Unix seconds (see :mod:`fprimepy.core.clock`).
:class:`RisingTimeTags` keeps a downlink's tags from repeating (see :mod:`fprimepy.gds.link`).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

from fprimepy.core.fw import PacketType, Time

__all__ = (
    "TIME_SIZE",
    "CommandPacket",
    "EventPacket",
    "Packet",
    "PacketError",
    "PacketType",
    "RisingTimeTags",
    "TelemetryPacket",
    "decode_packet",
    "decode_time",
    "encode_command",
    "encode_event",
    "encode_telemetry",
    "encode_time",
)


class PacketError(ValueError):
    """A packet could not be decoded (too short, unknown descriptor)."""


_TIME = struct.Struct(">HBII")
_DESC = struct.Struct(">H")
_DESC_ID = struct.Struct(">HI")
_ID = struct.Struct(">I")
TIME_SIZE = _TIME.size  # 11


def encode_time(t: Time) -> bytes:
    return _TIME.pack(t.base, t.context, t.seconds, t.useconds)


def decode_time(data: bytes, offset: int = 0) -> Time:
    try:
        base, context, seconds, useconds = _TIME.unpack_from(data, offset)
    except struct.error as exc:
        raise PacketError(f"time tag truncated at byte {offset}") from exc
    return Time(seconds, useconds, base, context)


class RisingTimeTags:
    """Makes repeated time tags of a packet stream strictly increasing, a microsecond apart.

    fprime-gds keeps its histories in time-tag order and ``fprime-cli events`` (following, without
    ``-t``) shows next only an item *later* than the last one shown, so of several packets with the
    same tag it shows the first alone. On a virtual clock every event of one instant has the same
    tag (a command's ``OpCodeDispatched``, its events and ``OpCodeCompleted``, for instance). A tag
    equal to the previous one, or within the microseconds already used up by such a run, goes out
    1 µs after the last tag sent; a later tag goes out as it is, and so does an earlier one (out of
    order: fprime-gds sorts it in), so a tag moves by at most the length of a run of equal tags.
    """

    def __init__(self) -> None:
        self._key: tuple[int, int] | None = None  # (base, context) of the run
        self._given = 0  # the latest tag received, in microseconds
        self._sent = 0  # the latest tag sent, in microseconds

    def __call__(self, t: Time) -> Time:
        micros = t.seconds * 1_000_000 + t.useconds
        key = (t.base, t.context)
        if key != self._key or micros > self._sent:
            self._key, self._given, self._sent = key, micros, micros
            return t
        if micros < self._given:
            return t
        self._given = micros
        self._sent += 1
        return Time(self._sent // 1_000_000, self._sent % 1_000_000, t.base, t.context)


def encode_command(opcode: int, args: bytes = b"") -> bytes:
    return _DESC_ID.pack(PacketType.FW_PACKET_COMMAND, opcode) + args


def encode_event(event_id: int, time: Time, args: bytes = b"") -> bytes:
    return _DESC_ID.pack(PacketType.FW_PACKET_LOG, event_id) + encode_time(time) + args


def encode_telemetry(channel_id: int, time: Time, value: bytes) -> bytes:
    """One ``[id][time][value]`` triple (F Prime's TlmChan may pack several in one packet)."""
    return _DESC_ID.pack(PacketType.FW_PACKET_TELEM, channel_id) + encode_time(time) + value


@dataclass(frozen=True)
class CommandPacket:
    opcode: int
    args: bytes


@dataclass(frozen=True)
class EventPacket:
    id: int
    time: Time
    args: bytes


@dataclass(frozen=True)
class TelemetryPacket:
    """The body after the descriptor: ``[id][time][value]`` triples, decoded with the dictionary."""

    body: bytes


Packet = CommandPacket | EventPacket | TelemetryPacket


def decode_packet(data: bytes) -> Packet:
    """The packet in ``data`` (its descriptor first).

    Raises:
        PacketError: for a truncated packet or a descriptor other than command, event, telemetry.
    """
    if len(data) < _DESC.size:
        raise PacketError(f"packet of {len(data)} bytes has no descriptor")
    (desc,) = _DESC.unpack_from(data)
    if desc == PacketType.FW_PACKET_TELEM:
        return TelemetryPacket(data[2:])
    if len(data) < _DESC_ID.size:
        raise PacketError(f"packet of {len(data)} bytes is too short for descriptor {desc}")
    (ident,) = _ID.unpack_from(data, 2)
    if desc == PacketType.FW_PACKET_COMMAND:
        return CommandPacket(ident, data[6:])
    if desc == PacketType.FW_PACKET_LOG:
        return EventPacket(ident, decode_time(data, 6), data[6 + TIME_SIZE :])
    try:
        name = PacketType(desc).name
    except ValueError:
        name = f"unknown descriptor {desc:#x}"
    raise PacketError(f"packet type {name} is not handled")
