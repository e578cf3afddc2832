"""``HOST:PORT`` on command lines."""

from __future__ import annotations

from fprimepy.errors import InputError

__all__ = ("DEFAULT_HOST", "parse_address")

DEFAULT_HOST = "127.0.0.1"


def parse_address(text: str, *, option: str = "address", listen: bool = False) -> tuple[str, int]:
    """``"127.0.0.1:50000"`` -> ``("127.0.0.1", 50000)``; ``":50000"`` or ``"50000"`` use 127.0.0.1.

    With ``listen``, port 0 is allowed (the system picks a free port).

    Raises:
        InputError: if the port is not a number from 1 to 65535.
    """
    host, sep, port = text.rpartition(":")
    if not sep:
        host, port = "", text
    try:
        number = int(port)
    except ValueError:
        raise InputError(f"{option} {text!r}: expected HOST:PORT with a numeric port") from None
    if not (0 if listen else 1) <= number < 65536:
        low = 0 if listen else 1
        raise InputError(f"{option} {text!r}: port must be {low} to 65535")
    return host or DEFAULT_HOST, number
