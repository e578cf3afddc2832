"""The wire encoding of port calls between nodes: declared, versioned, big-endian.

Every message starts with the version byte :data:`WIRE_VERSION`. A port's arguments follow in
declaration order (``PortType.arguments()``), each in F Prime's big-endian serialization
(:func:`fprimepy.core.types.serialize`) when its annotation is an F Prime type (``U8`` ...
``String[n]``, ``bool``, ``int``, ``float``, ``str``, an ``IntEnum``). The framework's own types get
fixed layouts: ``Time`` as ``U16 base, U8 context, U32 seconds, U32 useconds`` (F Prime's
``Fw::Time``), ``bytes`` as ``U32 length`` + bytes, ``EventRecord`` and ``TlmRecord`` field by field.
Arguments typed ``Any`` (command arguments, telemetry values, event arguments) are *tagged*: one
type byte, then the value.

Message layouts (after the version byte)::

    one-way (async ports, events, telemetry):  U64 sender epoch, U64 sequence of the first message,
                                               then the messages, each framed: its arguments, and
                                               before them a U32 length unless every argument is a
                                               plain number or bool (then all messages of the
                                               port have one size: no length is needed)
    request (sync and guarded ports):          arguments
    reply:                                      U8 status (0 ok, 1 error), result | U16-length text
"""

from __future__ import annotations

import enum
import struct
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from fprimepy.core.fw import EventRecord, Severity, Time, TlmRecord
from fprimepy.core.ports import Port
from fprimepy.core.types import base_type, fw_type_of

__all__ = (
    "WIRE_VERSION",
    "OneWayBatch",
    "PortCodec",
    "WireError",
    "decode_any",
    "decode_batch",
    "decode_batch_header",
    "decode_reply",
    "decode_request",
    "encode_any",
    "encode_batch",
    "encode_framed_batch",
    "encode_reply_error",
    "encode_reply_ok",
    "encode_request",
)

WIRE_VERSION = 2
"""Bumped whenever a layout in this module changes; a receiver rejects any other version."""

Encoder = Callable[[Any], bytes]
Decoder = Callable[[bytes, int], tuple[Any, int]]


class WireError(ValueError):
    """A message that cannot be decoded (wrong version, truncated, unknown tag)."""


_U8, _U16, _U32, _U64 = (
    struct.Struct(">B"),
    struct.Struct(">H"),
    struct.Struct(">I"),
    struct.Struct(">Q"),
)
_I64, _F64 = struct.Struct(">q"), struct.Struct(">d")
_HEADER = struct.Struct(">BQQ")
_TIME = struct.Struct(">HBII")


def _unpack(s: struct.Struct, data: bytes, offset: int) -> tuple[Any, ...]:
    try:
        return s.unpack_from(data, offset)
    except struct.error as exc:
        raise WireError(f"message truncated at byte {offset}") from exc


def _enc_text(value: str) -> bytes:
    raw = value.encode("utf-8")
    return _U32.pack(len(raw)) + raw


def _dec_text(data: bytes, offset: int) -> tuple[str, int]:
    (n,) = _unpack(_U32, data, offset)
    start = offset + 4
    if start + n > len(data):
        raise WireError(f"text of {n} bytes runs past the end of the message")
    return data[start : start + n].decode("utf-8"), start + n


def _enc_bytes(value: bytes) -> bytes:
    return _U32.pack(len(value)) + bytes(value)


def _dec_bytes(data: bytes, offset: int) -> tuple[bytes, int]:
    (n,) = _unpack(_U32, data, offset)
    start = offset + 4
    if start + n > len(data):
        raise WireError(f"bytes of length {n} run past the end of the message")
    return bytes(data[start : start + n]), start + n


def _enc_time(t: Time) -> bytes:
    return _TIME.pack(t.base, t.context, t.seconds, t.useconds)


def _dec_time(data: bytes, offset: int) -> tuple[Time, int]:
    base, context, seconds, useconds = _unpack(_TIME, data, offset)
    return Time(seconds, useconds, base, context), offset + _TIME.size


# ---------------------------------------------------------------- tagged values (``Any``)
_NONE, _FALSE, _TRUE, _INT, _FLOAT, _STR, _BYTES, _TUPLE, _LIST, _DICT, _TIME_TAG = range(11)


def encode_any(value: Any) -> bytes:
    """A dynamically typed value: one tag byte, then the value (ints as I64, floats as F64)."""
    if value is None:
        return bytes((_NONE,))
    if value is True or value is False:
        return bytes((_TRUE if value else _FALSE,))
    if isinstance(value, int):
        return bytes((_INT,)) + _I64.pack(int(value))
    if isinstance(value, float):
        return bytes((_FLOAT,)) + _F64.pack(value)
    if isinstance(value, str):
        return bytes((_STR,)) + _enc_text(value)
    if isinstance(value, bytes | bytearray | memoryview):
        return bytes((_BYTES,)) + _enc_bytes(bytes(value))
    if isinstance(value, Time):
        return bytes((_TIME_TAG,)) + _enc_time(value)
    if isinstance(value, tuple | list):
        tag = _TUPLE if isinstance(value, tuple) else _LIST
        return bytes((tag,)) + _U32.pack(len(value)) + b"".join(encode_any(v) for v in value)
    if isinstance(value, dict):
        parts = [encode_any(k) + encode_any(v) for k, v in value.items()]
        return bytes((_DICT,)) + _U32.pack(len(parts)) + b"".join(parts)
    raise TypeError(f"{type(value).__name__} value {value!r} cannot be sent to another node")


def decode_any(data: bytes, offset: int = 0) -> tuple[Any, int]:
    """Read a value written by :func:`encode_any`; returns it and the offset after it."""
    (tag,) = _unpack(_U8, data, offset)
    offset += 1
    if tag == _NONE:
        return None, offset
    if tag in (_FALSE, _TRUE):
        return tag == _TRUE, offset
    if tag == _INT:
        return _unpack(_I64, data, offset)[0], offset + 8
    if tag == _FLOAT:
        return _unpack(_F64, data, offset)[0], offset + 8
    if tag == _STR:
        return _dec_text(data, offset)
    if tag == _BYTES:
        return _dec_bytes(data, offset)
    if tag == _TIME_TAG:
        return _dec_time(data, offset)
    if tag in (_TUPLE, _LIST):
        (n,) = _unpack(_U32, data, offset)
        offset += 4
        items = []
        for _ in range(n):
            item, offset = decode_any(data, offset)
            items.append(item)
        return (tuple(items) if tag == _TUPLE else items), offset
    if tag == _DICT:
        (n,) = _unpack(_U32, data, offset)
        offset += 4
        result = {}
        for _ in range(n):
            key, offset = decode_any(data, offset)
            result[key], offset = decode_any(data, offset)
        return result, offset
    raise WireError(f"unknown value tag {tag} at byte {offset - 1}")


# ---------------------------------------------------------------- records
def _enc_event(r: EventRecord) -> bytes:
    return b"".join(
        (
            _U32.pack(r.id),
            _enc_text(r.instance),
            _enc_text(r.name),
            _U8.pack(int(r.severity)),
            _enc_time(r.time),
            encode_any(tuple(int(a) if isinstance(a, enum.IntEnum) else a for a in r.args)),
            _enc_text(r.text),
        )
    )


def _dec_event(data: bytes, offset: int) -> tuple[EventRecord, int]:
    (ident,) = _unpack(_U32, data, offset)
    instance, offset = _dec_text(data, offset + 4)
    name, offset = _dec_text(data, offset)
    (severity,) = _unpack(_U8, data, offset)
    time, offset = _dec_time(data, offset + 1)
    args, offset = decode_any(data, offset)
    text, offset = _dec_text(data, offset)
    return EventRecord(ident, instance, name, Severity(severity), time, tuple(args), text), offset


def _enc_tlm(r: TlmRecord) -> bytes:
    value = int(r.value) if isinstance(r.value, enum.IntEnum) else r.value
    return b"".join(
        (
            _U32.pack(r.id),
            _enc_text(r.instance),
            _enc_text(r.name),
            _enc_time(r.time),
            encode_any(value),
        )
    )


def _dec_tlm(data: bytes, offset: int) -> tuple[TlmRecord, int]:
    (ident,) = _unpack(_U32, data, offset)
    instance, offset = _dec_text(data, offset + 4)
    name, offset = _dec_text(data, offset)
    time, offset = _dec_time(data, offset)
    value, offset = decode_any(data, offset)
    return TlmRecord(ident, instance, name, time, value), offset


_FIXED: dict[Any, tuple[Encoder, Decoder]] = {
    Time: (_enc_time, _dec_time),
    EventRecord: (_enc_event, _dec_event),
    TlmRecord: (_enc_tlm, _dec_tlm),
    bytes: (_enc_bytes, _dec_bytes),
}


def _codec_of(annotation: Any) -> tuple[Encoder, Decoder]:
    fixed = _FIXED.get(annotation)
    if fixed is not None:
        return fixed
    try:
        t = fw_type_of(annotation)
    except TypeError:
        return encode_any, decode_any
    if t.is_string:
        return _string_codec(t.size)
    return _number_codec(t.fmt, base_type(annotation))


def _string_codec(size: int) -> tuple[Encoder, Decoder]:
    limit = size or None

    def enc(value: Any) -> bytes:
        data = str(value).encode("utf-8")[:limit]
        return _U16.pack(len(data)) + data

    def dec(data: bytes, offset: int) -> tuple[Any, int]:
        (n,) = _unpack(_U16, data, offset)
        start = offset + 2
        if start + n > len(data):
            raise WireError(f"string of {n} bytes runs past the end of the message")
        return data[start : start + n].decode("utf-8"), start + n

    return enc, dec


def _number_codec(fmt: str, py: Any) -> tuple[Encoder, Decoder]:
    s = struct.Struct(fmt)
    size = s.size
    if isinstance(py, type) and issubclass(py, enum.IntEnum):
        enum_type = py

        def enc_enum(value: Any) -> bytes:
            return s.pack(int(value))

        def dec_enum(data: bytes, offset: int) -> tuple[Any, int]:
            (value,) = _unpack(s, data, offset)
            try:
                return enum_type(value), offset + size
            except ValueError as exc:
                raise WireError(str(exc)) from None

        return enc_enum, dec_enum

    def dec(data: bytes, offset: int) -> tuple[Any, int]:
        return _unpack(s, data, offset)[0], offset + size

    return s.pack, dec


def _plain_struct(arguments: tuple[tuple[str, Any], ...]) -> struct.Struct | None:
    """One struct for a port whose arguments are all plain numbers or bools (the fast path)."""
    fmts = []
    for _, annotation in arguments:
        if annotation in _FIXED:
            return None
        try:
            t = fw_type_of(annotation)
        except TypeError:
            return None
        py = base_type(annotation)
        if t.is_string or (isinstance(py, type) and issubclass(py, enum.IntEnum)):
            return None
        fmts.append(t.fmt[1:])
    return struct.Struct(">" + "".join(fmts)) if fmts else None


# ---------------------------------------------------------------- ports
class PortCodec:
    """Encodes the arguments and the return value of one port type."""

    def __init__(self, port_type: type[Port]) -> None:
        self.port_type = port_type
        self.names = tuple(n for n, _ in port_type.arguments())
        self._args = tuple(_codec_of(a) for _, a in port_type.arguments())
        # all arguments plain numbers: one pack per message, one unpack per batch, and in a
        # one-way batch the messages follow one another with no length (they have one size)
        self._plain = _plain_struct(port_type.arguments())
        returns = port_type.__port_returns__
        self.returns = returns
        self._result = _codec_of(returns) if returns is not None else (encode_any, decode_any)

    def encode_args(self, args: tuple[Any, ...]) -> bytes:
        if len(args) != len(self._args):
            raise TypeError(
                f"port {self.port_type.__name__} takes {len(self._args)} argument(s), got {len(args)}"
            )
        if self._plain is not None:
            try:
                return self._plain.pack(*args)
            except struct.error as exc:
                raise ValueError(f"port {self.port_type.__name__}: {exc}") from None
        return b"".join(enc(v) for (enc, _), v in zip(self._args, args, strict=True))

    @property
    def fixed_size(self) -> bool:
        """Whether every message of the port has one size (all arguments plain numbers or
        bools): in a one-way batch its messages are not framed by a length."""
        return self._plain is not None

    @property
    def framed_packer(self) -> Callable[..., bytes] | None:
        """For a port whose arguments are all plain numbers, a C-level callable that packs the
        arguments (``packer(*args)``) into the same bytes as :meth:`encode_framed`, raising
        ``struct.error`` where :meth:`encode_framed` would raise (call it then for the error);
        ``None`` for other ports."""
        plain = self._plain
        return None if plain is None else plain.pack

    def encode_framed(self, args: tuple[Any, ...]) -> bytes:
        """One message as it travels in a one-way batch (:func:`encode_framed_batch`): the
        :meth:`encode_args` bytes, after a ``U32 length`` unless the port is :attr:`fixed_size`."""
        body = self.encode_args(args)
        return body if self._plain is not None else _U32.pack(len(body)) + body

    def decode_batch_args(self, data: bytes) -> list[tuple[Any, ...]] | None:
        """The arguments of every message of a one-way batch of a :attr:`fixed_size` port, at
        once; ``None`` for other ports (then :func:`decode_batch`, and :meth:`decode_args` for
        each body). The header is not read (:func:`decode_batch_header`)."""
        arguments = self.iter_batch_args(data)
        return None if arguments is None else list(arguments)

    def iter_batch_args(self, data: bytes) -> Iterator[tuple[Any, ...]] | None:
        """Like :meth:`decode_batch_args`, but an iterator: the batch is checked at once, each
        message unpacked (in C) only when it is taken, so a batch waiting in a queue is its
        bytes, not a tuple per message. ``operator.length_hint`` of it is the number of
        messages left. A batch that is not a whole number of messages is a :class:`WireError`."""
        plain = self._plain
        if plain is None:
            return None
        view = memoryview(data)[_HEADER.size :]
        if len(view) % plain.size:
            raise WireError(
                f"a batch of {len(view)} bytes is not a whole number of {plain.size}-byte "
                f"{self.port_type.__name__} messages"
            )
        return plain.iter_unpack(view)

    def decode_args(self, data: bytes, offset: int = 0) -> tuple[Any, ...]:
        plain = self._plain
        if plain is not None:
            if len(data) - offset != plain.size:
                raise WireError(
                    f"port {self.port_type.__name__} takes {plain.size} byte(s), not {len(data) - offset}"
                )
            return plain.unpack_from(data, offset)
        values = []
        for _, dec in self._args:
            value, offset = dec(data, offset)
            values.append(value)
        if offset != len(data):
            raise WireError(f"{len(data) - offset} unexpected byte(s) after the arguments")
        return tuple(values)

    def encode_result(self, value: Any) -> bytes:
        return self._result[0](value)

    def decode_result(self, data: bytes, offset: int = 0) -> Any:
        value, end = self._result[1](data, offset)
        if end != len(data):
            raise WireError(f"{len(data) - end} unexpected byte(s) after the result")
        return value


@dataclass(frozen=True)
class OneWayBatch:
    """Decoded one-way messages: who sent them (its epoch), the first one's place in the
    connection (the others follow it), their bodies."""

    epoch: int
    first_seq: int
    bodies: list[bytes]


def _check_version(data: bytes) -> None:
    if not data:
        raise WireError("empty message")
    if data[0] != WIRE_VERSION:
        raise WireError(
            f"wire version {data[0]} is not supported (this node speaks {WIRE_VERSION})"
        )


def encode_batch(epoch: int, first_seq: int, bodies: list[bytes]) -> bytes:
    parts = [_HEADER.pack(WIRE_VERSION, epoch, first_seq)]
    for body in bodies:
        parts.append(_U32.pack(len(body)))
        parts.append(body)
    return b"".join(parts)


def encode_framed_batch(epoch: int, first_seq: int, framed: list[bytes]) -> bytes:
    """A one-way batch of messages framed by :meth:`PortCodec.encode_framed` (for a port that is
    not :attr:`~PortCodec.fixed_size`, the same bytes as :func:`encode_batch` of their bodies)."""
    return _HEADER.pack(WIRE_VERSION, epoch, first_seq) + b"".join(framed)


def decode_batch_header(data: bytes) -> tuple[int, int]:
    """The sender's epoch and the first message's sequence number of a one-way batch."""
    _check_version(data)
    _, epoch, first = _unpack(_HEADER, data, 0)
    return epoch, first


def decode_batch(data: bytes) -> OneWayBatch:
    _check_version(data)
    _, epoch, first = _unpack(_HEADER, data, 0)
    bodies = []
    offset, end = _HEADER.size, len(data)
    while offset < end:
        (n,) = _unpack(_U32, data, offset)
        offset += 4
        if offset + n > end:
            raise WireError(f"message of {n} bytes runs past the end of the batch")
        bodies.append(data[offset : offset + n])
        offset += n
    return OneWayBatch(epoch, first, bodies)


def encode_request(body: bytes) -> bytes:
    return bytes((WIRE_VERSION,)) + body


def decode_request(data: bytes) -> bytes:
    _check_version(data)
    return data[1:]


def encode_reply_ok(result: bytes) -> bytes:
    return bytes((WIRE_VERSION, 0)) + result


def encode_reply_error(message: str) -> bytes:
    raw = message.encode("utf-8")[:65535]
    return bytes((WIRE_VERSION, 1)) + _U16.pack(len(raw)) + raw


def decode_reply(data: bytes) -> tuple[bool, bytes | str]:
    """``(True, result bytes)`` or ``(False, error text)``."""
    _check_version(data)
    (status,) = _unpack(_U8, data, 1)
    if status == 0:
        return True, data[2:]
    (n,) = _unpack(_U16, data, 2)
    return False, data[4 : 4 + n].decode("utf-8", "replace")
