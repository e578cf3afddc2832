"""A passive counter with a parameter, a guarded command and a throttled event."""

from __future__ import annotations

from typing import Any

from fprimepy import (
    U32,
    PassiveComponent,
    Severity,
    command,
    event,
    parameter,
    sync_input,
    telemetry,
)
from fprimepy.core.fw import Sched

__all__ = ("Counter",)


class Counter(PassiveComponent):
    """Adds ``STEP`` on every tick; reports every ``milestone`` counts (throttled)."""

    STEP = parameter(U32, default=1, id=0)

    Count = telemetry(U32, id=0, update="on_change")

    def __init__(self, name: str, *, milestone: int = 10, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.milestone = milestone
        self.count = 0

    @sync_input(Sched)
    def schedIn(self, index: int, context: int) -> None:
        before = self.count // self.milestone
        self.count += self.STEP.value
        self.Count.write(self.count)
        if self.count // self.milestone > before:
            self.Milestone(self.count)

    @command(kind="guarded")
    def Counter_Set(self, value: U32) -> None:
        """Set the count."""
        self.count = value
        self.Count.write(value)
        self.CountSet(value)

    @event(Severity.ACTIVITY_HI, "Count reached {}", id=0, throttle=3, every=10.0)
    def Milestone(self, count: U32) -> None: ...

    @event(Severity.ACTIVITY_HI, "Count set to {}", id=1)
    def CountSet(self, count: U32) -> None: ...
