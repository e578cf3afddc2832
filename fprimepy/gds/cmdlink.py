"""Command responses over the ground link, for the client that sent the command.

F Prime's ground system learns a command's outcome from the dispatcher's events
(``OpCodeCompleted``, ``OpCodeError``): every client sees them, they carry only the opcode, and an
event filter (``eventLogger.SET_EVENT_FILTER COMMAND false``) suppresses them. A fprimepy client
instead sends its command with a tag of its own choosing and gets one response packet carrying
that tag, on its own connection only, whatever the filters: the response is the future the
dispatcher resolves for that very command (its sequence number, not its opcode), not an event.

As for the dictionary (:mod:`fprimepy.gds.dictlink`), the client asks first: it sends a Hello
right after connecting, and uses tagged commands only once the server has answered with a
Welcome. fprime-gds never sends any of these packets, so to it the link stays plain F Prime (or
CCSDS): plain command packets, answers by events. A server that does not answer (an older
fprimepy) leaves the client on plain commands and events.

Every packet is an ordinary framed packet whose descriptor is the fprimepy-specific ``0x0151``
(:data:`COMMAND_DESCRIPTOR`, next to the dictionary's ``0x0150``; a valid CCSDS APID too),
followed by a magic word. All big-endian::

    Header   : [desc=0x0151 : U16]["FPYCMD" : 6 bytes][version=1 : U8][kind : U8]
    Hello    : Header(kind=0)                                             ground -> flight
    Welcome  : Header(kind=1)[in-flight bound : U16]                      flight -> ground
    Command  : Header(kind=2)[tag : U32][opcode : U32][arguments...]      ground -> flight
    Response : Header(kind=3)[tag : U32][opcode : U32][response : U8]     flight -> ground
    Challenge: Header(kind=4)[nonce : 16 bytes]                           flight -> ground
    Proof    : Header(kind=5)[HMAC-SHA256(token, context + nonce) : 32]   ground -> flight
    Refusal  : Header(kind=6)[reason : UTF-8 text]                        flight -> ground

The Welcome gives the number of commands of one connection the server keeps in flight at once
(it stops reading the connection at that number, see :mod:`fprimepy.gds.uplink`). A command the
dispatcher forgets (``cmdDisp.CMD_CLEAR_TRACKING``) gets no response.

A server run with a token (``fprimepy run --serve ... --token-file FILE``, :mod:`fprimepy.gds.auth`)
sends a Challenge as soon as a client connects and takes nothing else from it until its Proof: a
client with the token waits for the Challenge before its Hello. A wrong Proof, any other packet
first, or none within :data:`~fprimepy.gds.auth.AUTH_WITHIN` seconds gets a Refusal saying why,
and the connection is closed. Until then the client is sent no events, telemetry or dictionary.
"""

from __future__ import annotations

import enum
import struct
from dataclasses import dataclass

from fprimepy.core.fw import CmdResponse

__all__ = (
    "COMMAND_DESCRIPTOR",
    "NONCE_SIZE",
    "PROOF_SIZE",
    "Challenge",
    "CommandLinkError",
    "Hello",
    "Kind",
    "Proof",
    "Refusal",
    "TaggedCommand",
    "TaggedResponse",
    "Welcome",
    "decode",
    "encode_challenge",
    "encode_command",
    "encode_hello",
    "encode_proof",
    "encode_refusal",
    "encode_response",
    "encode_welcome",
    "is_command_link_packet",
)

COMMAND_DESCRIPTOR = 0x0151
MAGIC = b"FPYCMD"
VERSION = 1

_HEADER = struct.Struct(f">H{len(MAGIC)}sBB")
_TAG_OPCODE = struct.Struct(">II")
_RESPONSE = struct.Struct(">IIB")
_BOUND = struct.Struct(">H")
_PREFIX = COMMAND_DESCRIPTOR.to_bytes(2, "big") + MAGIC
NONCE_SIZE = 16
PROOF_SIZE = 32
_MAX_REASON = 200


class Kind(enum.IntEnum):
    HELLO = 0
    WELCOME = 1
    COMMAND = 2
    RESPONSE = 3
    CHALLENGE = 4
    PROOF = 5
    REFUSAL = 6


class CommandLinkError(ValueError):
    """A command-link packet that cannot be decoded."""


@dataclass(frozen=True)
class Hello:
    pass


@dataclass(frozen=True)
class Welcome:
    in_flight: int


@dataclass(frozen=True)
class TaggedCommand:
    tag: int
    opcode: int
    args: bytes


@dataclass(frozen=True)
class TaggedResponse:
    tag: int
    opcode: int
    response: CmdResponse


@dataclass(frozen=True)
class Challenge:
    nonce: bytes


@dataclass(frozen=True)
class Proof:
    mac: bytes


@dataclass(frozen=True)
class Refusal:
    reason: str


def is_command_link_packet(packet: bytes) -> bool:
    """Whether ``packet`` (descriptor first) belongs to the command link."""
    return len(packet) >= _HEADER.size and packet[: len(_PREFIX)] == _PREFIX


def _header(kind: Kind) -> bytes:
    return _HEADER.pack(COMMAND_DESCRIPTOR, MAGIC, VERSION, kind)


def encode_hello() -> bytes:
    return _header(Kind.HELLO)


def encode_welcome(in_flight: int) -> bytes:
    return _header(Kind.WELCOME) + _BOUND.pack(min(max(in_flight, 0), 0xFFFF))


def encode_command(tag: int, opcode: int, args: bytes = b"") -> bytes:
    return _header(Kind.COMMAND) + _TAG_OPCODE.pack(tag & 0xFFFFFFFF, opcode) + args


def encode_response(tag: int, opcode: int, response: CmdResponse) -> bytes:
    return _header(Kind.RESPONSE) + _RESPONSE.pack(tag, opcode, int(response))


def encode_challenge(nonce: bytes) -> bytes:
    if len(nonce) != NONCE_SIZE:
        raise ValueError(f"a challenge nonce is {NONCE_SIZE} bytes, not {len(nonce)}")
    return _header(Kind.CHALLENGE) + nonce


def encode_proof(mac: bytes) -> bytes:
    if len(mac) != PROOF_SIZE:
        raise ValueError(f"a proof is {PROOF_SIZE} bytes, not {len(mac)}")
    return _header(Kind.PROOF) + mac


def encode_refusal(reason: str) -> bytes:
    return _header(Kind.REFUSAL) + reason.encode("utf-8")[:_MAX_REASON]


Packet = Hello | Welcome | TaggedCommand | TaggedResponse | Challenge | Proof | Refusal


def decode(packet: bytes) -> Packet:
    """The command-link packet in ``packet`` (see :func:`is_command_link_packet`).

    Raises:
        CommandLinkError: for another version, an unknown kind or a malformed body.
    """
    _, _, version, kind = _HEADER.unpack_from(packet)
    if version != VERSION:
        raise CommandLinkError(f"command link version {version}, not {VERSION}")
    body = packet[_HEADER.size :]
    try:
        if kind == Kind.HELLO and not body:
            return Hello()
        if kind == Kind.WELCOME and len(body) == _BOUND.size:
            return Welcome(_BOUND.unpack(body)[0])
        if kind == Kind.COMMAND and len(body) >= _TAG_OPCODE.size:
            tag, opcode = _TAG_OPCODE.unpack_from(body)
            return TaggedCommand(tag, opcode, body[_TAG_OPCODE.size :])
        if kind == Kind.RESPONSE and len(body) == _RESPONSE.size:
            tag, opcode, response = _RESPONSE.unpack(body)
            return TaggedResponse(tag, opcode, CmdResponse(response))
        if kind == Kind.CHALLENGE and len(body) == NONCE_SIZE:
            return Challenge(body)
        if kind == Kind.PROOF and len(body) == PROOF_SIZE:
            return Proof(body)
        if kind == Kind.REFUSAL and len(body) <= _MAX_REASON:
            return Refusal(body.decode("utf-8", errors="replace"))
    except ValueError as exc:  # an unknown response code
        raise CommandLinkError(str(exc)) from None
    raise CommandLinkError(f"malformed command link packet (kind {kind}, {len(body)} bytes)")
