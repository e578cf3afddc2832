"""Values on the ground link: command arguments typed on a console, and packets <-> records.

The argument half (:func:`split_arguments`, :func:`convert_argument`, :func:`encode_args`, ...)
lives in :mod:`fprimepy.topology.arguments`, the runtime level, because on-board components (the
sequencer) use it too; it is re-exported here for the ground system.
"""

from __future__ import annotations

import struct
from typing import Any

from fprimepy.core.events import python_format
from fprimepy.core.fw import EventRecord, TlmRecord
from fprimepy.core.types import deserialize, serialize
from fprimepy.gds.packets import (
    TIME_SIZE,
    EventPacket,
    PacketError,
    TelemetryPacket,
    decode_time,
    encode_event,
    encode_telemetry,
)
from fprimepy.topology.arguments import (
    Token,
    convert_argument,
    convert_values,
    decode_args,
    encode_args,
    split_arguments,
)
from fprimepy.topology.dictionary import Dictionary, EventDef

__all__ = (
    "Token",
    "convert_argument",
    "convert_values",
    "decode_args",
    "decode_event",
    "decode_telemetry",
    "encode_args",
    "event_packet",
    "split_arguments",
    "telemetry_packet",
)


# ---------------------------------------------------------------------- downlink records
def event_packet(dictionary: Dictionary, record: EventRecord) -> bytes:
    """The LOG packet of an event record (its arguments serialized by the dictionary's types)."""
    definition = dictionary.event_ids.get(record.id)
    if definition is None:
        raise PacketError(
            f"event id {record.id:#x} ({record.qualified_name}) is not in the dictionary"
        )
    body = b"".join(serialize(a.type, v) for a, v in zip(definition.args, record.args, strict=True))
    return encode_event(record.id, record.time, body)


def telemetry_packet(dictionary: Dictionary, record: TlmRecord) -> bytes:
    definition = dictionary.channel_ids.get(record.id)
    if definition is None:
        raise PacketError(
            f"channel id {record.id:#x} ({record.qualified_name}) is not in the dictionary"
        )
    return encode_telemetry(record.id, record.time, serialize(definition.type, record.value))


_FORMATS: dict[str, str] = {}


def _text(definition: EventDef, args: tuple[Any, ...]) -> str:
    fmt = _FORMATS.get(definition.format)
    if fmt is None:
        fmt = _FORMATS[definition.format] = python_format(definition.format)
    shown = tuple(getattr(a, "name", a) for a in args)
    try:
        return fmt.format(*shown)
    except (ValueError, IndexError, TypeError):
        return definition.format + " " + " ".join(str(a) for a in shown)


def decode_event(dictionary: Dictionary, packet: EventPacket) -> EventRecord:
    """An event record from a LOG packet, with its text formatted as the runtime formats it."""
    definition = dictionary.event_ids.get(packet.id)
    if definition is None:
        raise PacketError(f"unknown event id {packet.id:#x}")
    try:
        args, _ = decode_args(definition.args, packet.args) if definition.args else ((), 0)
    except ValueError as exc:
        raise PacketError(f"event {definition.name}: {exc}") from None
    return EventRecord(
        packet.id,
        definition.instance,
        definition.short_name,
        definition.severity,
        packet.time,
        args,
        _text(definition, args),
    )


_ID = struct.Struct(">I")


def decode_telemetry(dictionary: Dictionary, packet: TelemetryPacket) -> list[TlmRecord]:
    """Every ``[id][time][value]`` triple of a TELEM packet."""
    body = packet.body
    records: list[TlmRecord] = []
    offset = 0
    while offset < len(body):
        if len(body) - offset < 4 + TIME_SIZE:
            raise PacketError(f"telemetry packet truncated at byte {offset + 2}")
        (ident,) = _ID.unpack_from(body, offset)
        definition = dictionary.channel_ids.get(ident)
        if definition is None:
            raise PacketError(f"unknown channel id {ident:#x}")
        time = decode_time(body, offset + 4)
        try:
            value, offset = deserialize(definition.type, body, offset + 4 + TIME_SIZE)
        except ValueError as exc:
            raise PacketError(f"channel {definition.name}: {exc}") from None
        records.append(TlmRecord(ident, definition.instance, definition.short_name, time, value))
    return records
