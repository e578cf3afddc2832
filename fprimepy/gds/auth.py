"""Opt-in authentication of ground clients: a shared token, proven without being sent.

``fprimepy run --serve HOST:PORT --token-file FILE`` takes commands only from clients that know the
token in ``FILE``: ``fprimepy gds|cmd|seq run --connect HOST:PORT --token-file FILE`` (or with
``$FPRIMEPY_TOKEN_FILE`` set). The server sends each new connection a random nonce (a Challenge,
:mod:`fprimepy.gds.cmdlink`); the client answers ``HMAC-SHA256(token, CONTEXT + nonce)``, so the
token never crosses the link and an answer recorded on one connection is worthless on the next.
Until a connection has answered, it is sent nothing but the Challenge and what it sends is not
acted on.

This is authentication, not encryption: the link stays plain TCP, readable by whoever can read the
traffic (on loopback, the machine's administrators). fprime-gds knows no token: give it a
deployment without ``--token-file`` (it is then the ground system that listens, ``--gds``).

A token file holds one line (surrounding white space is ignored), for instance 32 random bytes in
hexadecimal: ``python3 -c "import secrets; print(secrets.token_hex(32))" > ground.token``, then
``chmod 600 ground.token``.
"""

from __future__ import annotations

import hashlib
import hmac
import os
import secrets

from fprimepy.errors import InputError, Location
from fprimepy.files import read_limited
from fprimepy.gds.cmdlink import NONCE_SIZE
from fprimepy.reading import decode_text

__all__ = (
    "AUTH_WITHIN",
    "CONTEXT",
    "MAX_TOKEN_BYTES",
    "TOKEN_ENV",
    "new_nonce",
    "proof",
    "read_token",
    "token_option",
    "verify",
)

TOKEN_ENV = "FPRIMEPY_TOKEN_FILE"
"""The environment variable naming a token file when ``--token-file`` is not given."""
AUTH_WITHIN = 5.0
"""Seconds a new connection has to prove it knows the token before it is closed."""
MAX_TOKEN_BYTES = 4096
CONTEXT = b"fprimepy ground link token proof v1\x00"
"""What the proof's message starts with, so that it proves nothing in any other protocol."""


def read_token(path: str | os.PathLike[str]) -> bytes:
    """The token in the file ``path``: its text without surrounding white space.

    Raises:
        InputError: if the file is missing, not a regular file, larger than
            :data:`MAX_TOKEN_BYTES`, not text, empty, or holds more than one line.
    """
    file = os.fspath(path)
    token = decode_text(read_limited(file, MAX_TOKEN_BYTES), file).strip()
    if not token:
        raise InputError("the token file is empty", Location(file))
    if "\n" in token or "\r" in token:
        raise InputError("a token file holds one line", Location(file))
    return token.encode("utf-8")


def token_option(path: str | None) -> bytes | None:
    """The token named by ``--token-file`` (``path``) or else by ``$FPRIMEPY_TOKEN_FILE``;
    ``None`` when neither is given.

    Raises:
        InputError: see :func:`read_token`.
    """
    chosen = path or os.environ.get(TOKEN_ENV)
    return read_token(chosen) if chosen else None


def new_nonce() -> bytes:
    return secrets.token_bytes(NONCE_SIZE)


def proof(token: bytes, nonce: bytes) -> bytes:
    """``HMAC-SHA256(token, CONTEXT + nonce)`` (RFC 2104), what a client answers a Challenge."""
    return hmac.new(token, CONTEXT + nonce, hashlib.sha256).digest()


def verify(token: bytes, nonce: bytes, mac: bytes) -> bool:
    """Whether ``mac`` is the proof for ``nonce`` (compared in constant time)."""
    return hmac.compare_digest(proof(token, nonce), mac)
