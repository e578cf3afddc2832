"""The transport's own component on every node: the events of peer presence and of delivery."""

from __future__ import annotations

from typing import Annotated, Any

from annotated_types import MaxLen

from fprimepy.core.component import PassiveComponent
from fprimepy.core.events import event
from fprimepy.core.fw import Severity
from fprimepy.core.types import U32, FwType

__all__ = ("MONITOR_BASE_ID", "TransportMonitor", "monitor_name")

MONITOR_BASE_ID = 0x7F00_0000
"""Node ``i``'s monitor has base id ``MONITOR_BASE_ID + 0x100 * i`` (clear of generated ids)."""


Name = Annotated[str, MaxLen(40), FwType("string", "", 40)]
"""``Name``, spelled so that type checkers read it."""
Path = Annotated[str, MaxLen(120), FwType("string", "", 120)]
Reason = Annotated[str, MaxLen(200), FwType("string", "", 200)]


def monitor_name(node: str) -> str:
    """The monitor instance of ``node`` (``groundTransport``)."""
    return f"{node}Transport"


class TransportMonitor(PassiveComponent):
    """Emits what the node's link sees: peers coming and going, messages dropped or delivered late.

    Its ``logOut`` goes to the ground node's event logger like any other instance's (through the
    transport when the logger is on another node).
    """

    def __init__(
        self, name: str, *, node: str = "", on_shutdown: Any = None, **kwargs: Any
    ) -> None:
        super().__init__(name, **kwargs)
        self.node = node or name
        self._on_shutdown = on_shutdown

    def shutdown(self) -> None:
        # first to shut down (it is the last instance): peers learn that this node leaves while
        # the rest of it still answers
        if self._on_shutdown is not None:
            self._on_shutdown()

    @event(Severity.ACTIVITY_HI, "[{}] node {} is present", id=0)
    def PEER_UP(self, node: Name, peer: Name) -> None: ...

    @event(Severity.WARNING_HI, "[{}] node {} went away", id=1)
    def PEER_LOST(self, node: Name, peer: Name) -> None: ...

    @event(
        Severity.WARNING_HI, "[{}] {} message(s) on {} were dropped while node {} was away", id=2
    )
    def MESSAGES_DROPPED(self, node: Name, count: U32, connection: Path, peer: Name) -> None: ...

    @event(
        Severity.ACTIVITY_LO,
        "[{}] {} message(s) on {} held while node {} was away, delivered",
        id=3,
    )
    def MESSAGES_DELIVERED(self, node: Name, count: U32, connection: Path, peer: Name) -> None: ...

    @event(
        Severity.WARNING_HI,
        "[{}] a message on {} met a full queue on arrival: {}",
        id=4,
        throttle=10,
        every=10.0,
    )
    def QUEUE_FULL_ON_ARRIVAL(self, node: Name, connection: Path, error: Reason) -> None: ...

    @event(Severity.WARNING_HI, "[{}] a message on {} was not delivered: {}", id=5, throttle=10)
    def DELIVERY_FAULT(self, node: Name, connection: Path, error: Reason) -> None: ...

    @event(Severity.WARNING_LO, "[{}] {} message(s) on {} never arrived (sequence gap)", id=6)
    def MESSAGES_LOST(self, node: Name, count: U32, connection: Path) -> None: ...

    @event(
        Severity.WARNING_LO,
        "[{}] {} read no parameter, the defaults are used: {}",
        id=7,
        throttle=5,
    )
    def PARAM_DEFAULTS(self, node: Name, connection: Path, error: Reason) -> None: ...
