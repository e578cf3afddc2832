"""The deployment's dictionary over the ground link, for ``--connect`` clients that have no file.

A ``fprimepy run --serve`` server knows its dictionary. A fprimepy client started without
``--dictionary`` asks for it once, right after connecting, and the server answers that client
alone, on that connection. F Prime's ground system (fprime-gds) never asks, so it never sees any of
these packets: to every client that does not ask, the link stays plain F Prime (or CCSDS) framing.

Every packet of the exchange is an ordinary framed packet whose descriptor is the fprimepy-specific
``0x0150`` (:data:`DICTIONARY_DESCRIPTOR`: none of the values F Prime reserves in ``ComCfg.Apid``,
and below ``0x800``, so it is also a valid CCSDS APID), followed by a magic word, so that nothing
else is mistaken for it. All big-endian::

    Header  : [desc=0x0150 : U16]["FPYDICT" : 7 bytes][version=1 : U8][kind : U8][transfer : U32]
    Request : Header(kind=0)                                                     ground -> flight
    Start   : Header(kind=1)[size : U32][CRC-32 : U32][encoding : U8]            flight -> ground
    Data    : Header(kind=2)[offset : U32][content bytes, 1..2048]               flight -> ground
    Error   : Header(kind=3)[UTF-8 message]                                      flight -> ground

The client picks the ``transfer`` number; the server echoes it in its answer (Start, then the Data
packets in order, back to back; or one Error). The content is the JSON dictionary ``fprimepy dict``
writes (:meth:`~fprimepy.gds.dictionary.Dictionary.to_json_text`), UTF-8, zlib-compressed
(``encoding`` 1; 0 is uncompressed); ``size`` and the CRC-32 are those of the content as sent. As in
F Prime's file downlink the transfer is a start packet, data packets at increasing offsets and a
checksum to close it.

Bounds: a Data packet carries at most :data:`CHUNK_SIZE` bytes, so every packet stays below the
4096 bytes fprime-gds and F Prime framing accept; the content is at most
:data:`MAX_CONTENT_SIZE` bytes and the JSON at most :data:`MAX_JSON_SIZE` once decompressed (a
client refuses a Start announcing more); a server answers at most :data:`MAX_REQUESTS` requests per
connection; and a client waits :data:`DICTIONARY_WAIT` seconds at most for the whole transfer. An
old fprimepy server ignores the request as an unknown packet and a fprime-gds-like peer does not
answer at all: the client then reports the address and suggests ``--dictionary FILE``.
"""

from __future__ import annotations

import enum
import json
import struct
import zlib

from fprimepy.errors import InputError
from fprimepy.gds.dictionary import Dictionary

__all__ = (
    "CHUNK_SIZE",
    "DICTIONARY_DESCRIPTOR",
    "DICTIONARY_WAIT",
    "MAX_CONTENT_SIZE",
    "MAX_JSON_SIZE",
    "MAX_REQUESTS",
    "DictionaryReceiver",
    "DictionaryServer",
    "DictionaryUnavailable",
    "Kind",
    "encode_request",
    "is_dictionary_packet",
)

DICTIONARY_DESCRIPTOR = 0x0150
MAGIC = b"FPYDICT"
VERSION = 1
CHUNK_SIZE = 2048
MAX_CONTENT_SIZE = 8 * 1024 * 1024
MAX_JSON_SIZE = 64 * 1024 * 1024
MAX_REQUESTS = 4
DICTIONARY_WAIT = 5.0

_HEADER = struct.Struct(f">H{len(MAGIC)}sBBI")
_START = struct.Struct(">IIB")
_OFFSET = struct.Struct(">I")
ENCODING_JSON = 0
ENCODING_ZLIB_JSON = 1


class Kind(enum.IntEnum):
    REQUEST = 0
    START = 1
    DATA = 2
    ERROR = 3


class DictionaryUnavailable(InputError):
    """A ``--connect`` peer did not give its dictionary (exit 2: the user should give a file)."""


def is_dictionary_packet(packet: bytes) -> bool:
    """Whether ``packet`` (descriptor first) belongs to the dictionary exchange."""
    return (
        len(packet) >= _HEADER.size
        and packet[:2] == DICTIONARY_DESCRIPTOR.to_bytes(2, "big")
        and packet[2 : 2 + len(MAGIC)] == MAGIC
    )


def _header(kind: Kind, transfer: int) -> bytes:
    return _HEADER.pack(DICTIONARY_DESCRIPTOR, MAGIC, VERSION, kind, transfer & 0xFFFFFFFF)


def encode_request(transfer: int) -> bytes:
    """The client's request (its ``transfer`` number comes back in every answering packet)."""
    return _header(Kind.REQUEST, transfer)


class DictionaryServer:
    """The server side: answers a request with the dictionary's packets."""

    def __init__(self, dictionary: Dictionary) -> None:
        self.dictionary = dictionary
        self._content: bytes | None = None

    def content(self) -> bytes:
        """The JSON dictionary, compressed (built on the first request, then kept)."""
        if self._content is None:
            text = self.dictionary.to_json_text().encode("utf-8")
            self._content = zlib.compress(text, 9)
        return self._content

    def answer(self, packet: bytes) -> list[bytes] | None:
        """The packets answering ``packet`` (a dictionary packet); ``None`` if it is no request."""
        _, _, version, kind, transfer = _HEADER.unpack_from(packet)
        if kind != Kind.REQUEST or len(packet) != _HEADER.size:
            return None
        if version != VERSION:
            return [_header(Kind.ERROR, transfer) + f"unsupported version {version}".encode()]
        content = self.content()
        if len(content) > MAX_CONTENT_SIZE:
            message = f"dictionary of {len(content)} bytes is too large to send"
            return [_header(Kind.ERROR, transfer) + message.encode()]
        start = _START.pack(len(content), zlib.crc32(content), ENCODING_ZLIB_JSON)
        packets = [_header(Kind.START, transfer) + start]
        data = _header(Kind.DATA, transfer)
        for offset in range(0, len(content), CHUNK_SIZE):
            chunk = content[offset : offset + CHUNK_SIZE]
            packets.append(data + _OFFSET.pack(offset) + chunk)
        return packets


class DictionaryReceiver:
    """The client side: collects one transfer and rebuilds the dictionary.

    ``where`` (``HOST:PORT``) names the peer in errors.
    """

    def __init__(self, transfer: int, where: str) -> None:
        self.transfer = transfer & 0xFFFFFFFF
        self.where = where
        self.text: str | None = None  # the JSON, once complete
        self._size: int | None = None
        self._crc = 0
        self._encoding = ENCODING_ZLIB_JSON
        self._content = bytearray()

    def request(self) -> bytes:
        return encode_request(self.transfer)

    def fail(self, why: str) -> DictionaryUnavailable:
        return DictionaryUnavailable(
            f"{self.where} {why}; give the dictionary with --dictionary FILE"
        )

    def feed(self, packet: bytes) -> Dictionary | None:
        """Take one dictionary packet; return the dictionary once the transfer is complete.

        Packets of another transfer are ignored.

        Raises:
            DictionaryUnavailable: if the server reports an error or the transfer is malformed.
        """
        _, _, version, kind, transfer = _HEADER.unpack_from(packet)
        if transfer != self.transfer or self.text is not None:
            return None
        body = packet[_HEADER.size :]
        if version != VERSION:
            raise self.fail(f"answered with dictionary protocol version {version}, not {VERSION}")
        if kind == Kind.ERROR:
            message = body.decode("utf-8", "replace")
            raise self.fail(f"could not send its dictionary: {message}")
        if kind == Kind.START:
            if len(body) != _START.size:
                raise self.fail("sent a malformed dictionary start packet")
            size, self._crc, self._encoding = _START.unpack(body)
            if size > MAX_CONTENT_SIZE:
                raise self.fail(
                    f"announced a dictionary of {size} bytes (at most {MAX_CONTENT_SIZE})"
                )
            if self._encoding not in (ENCODING_JSON, ENCODING_ZLIB_JSON):
                raise self.fail(f"sent its dictionary in an unknown encoding {self._encoding}")
            self._size = size
            self._content.clear()
        elif kind == Kind.DATA:
            if self._size is None or len(body) < _OFFSET.size:
                raise self.fail("sent dictionary data before its start")
            (offset,) = _OFFSET.unpack_from(body)
            chunk = body[_OFFSET.size :]
            if offset != len(self._content) or offset + len(chunk) > self._size:
                raise self.fail(f"sent dictionary data out of order (offset {offset})")
            self._content += chunk
        else:
            raise self.fail(f"sent an unknown dictionary packet (kind {kind})")
        if self._size is None or len(self._content) < self._size:
            return None
        return self._finish()

    def _finish(self) -> Dictionary:
        content = bytes(self._content)
        if zlib.crc32(content) != self._crc:
            raise self.fail("sent a dictionary whose CRC-32 does not match")
        if self._encoding == ENCODING_ZLIB_JSON:
            inflate = zlib.decompressobj()
            try:
                raw = inflate.decompress(content, MAX_JSON_SIZE)
            except zlib.error as exc:
                raise self.fail(f"sent a dictionary that does not decompress ({exc})") from None
            if inflate.unconsumed_tail or not inflate.eof:
                raise self.fail(f"sent a dictionary larger than {MAX_JSON_SIZE} bytes")
        else:
            raw = content
        try:
            data = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise self.fail(f"sent a dictionary that is not JSON ({exc})") from None
        if not isinstance(data, dict):
            raise self.fail("sent a dictionary that is not a JSON object")
        dictionary = Dictionary.from_json(data, f"dictionary from {self.where}")
        self.text = raw.decode("utf-8")
        return dictionary
