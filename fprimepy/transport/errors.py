"""Errors of cross-node port calls. Every message names the port and the node."""

from __future__ import annotations

from fprimepy.core.errors import PortError
from fprimepy.errors import RuntimeFault

__all__ = ("CallTimeoutError", "PeerUnavailableError", "RemoteCallError", "TransportError")


class TransportError(PortError, RuntimeFault):
    """A port call that crosses nodes failed."""


class PeerUnavailableError(TransportError):
    """The node that runs the called port is not reachable (absent, or nothing answers there)."""


class CallTimeoutError(TransportError):
    """A sync or guarded call to another node got no reply within its timeout."""


class RemoteCallError(TransportError):
    """The remote handler raised; the message carries its exception."""
