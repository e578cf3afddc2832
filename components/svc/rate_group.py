"""Rate groups (F Prime's ``Svc.RateGroupDriver`` and ``Svc.ActiveRateGroup``).

The driver ticks on the runtime's clock every ``period`` seconds and sends ``cycleOut[i]`` every
``dividers[i]`` ticks. A rate group, on each cycle, calls its members' ``Sched`` ports in order.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from fprimepy import (
    U32,
    ActiveComponent,
    PassiveComponent,
    Sched,
    Severity,
    async_input,
    event,
    output,
    telemetry,
)

__all__ = ("RateGroup", "RateGroupDriver")


class RateGroupDriver(PassiveComponent):
    """Divides a base tick of ``period`` seconds into several rates."""

    cycleOut = output(Sched, size=8)

    def __init__(
        self, name: str, *, period: float = 0.1, dividers: Sequence[int] = (1,), **kwargs: Any
    ) -> None:
        super().__init__(name, **kwargs)
        if len(dividers) > 8 or any(d < 1 for d in dividers):
            raise ValueError(
                f"{name}: dividers must be 1 to 8 positive integers, not {list(dividers)}"
            )
        self.period = period
        self.dividers = tuple(dividers)
        self.ticks = 0
        self.start_timer(period, self.tick)

    def tick(self) -> None:
        self.ticks += 1
        for i, divider in enumerate(self.dividers):
            if self.ticks % divider == 0 and self.cycleOut.is_connected(i):
                self.cycleOut[i](self.ticks)


class RateGroup(ActiveComponent):
    """Calls its members in order on every cycle; a cycle that arrives while one is queued slips."""

    RateGroupMemberOut = output(Sched, size=16)

    RgCycleSlips = telemetry(
        U32, id=0, update="on_change", description="Cycles dropped because the group was late"
    )
    RgCycles = telemetry(U32, id=1, description="Cycles run")

    def __init__(self, name: str, *, contexts: Sequence[int] = (), **kwargs: Any) -> None:
        kwargs.setdefault("queue_size", 2)
        super().__init__(name, **kwargs)
        self.contexts = tuple(contexts)
        self.cycles = 0
        self.slips = 0

    @async_input(Sched, queue_full="hook")
    def CycleIn(self, index: int, context: int) -> None:
        self.cycles += 1
        self.RgCycles.write(self.cycles)
        for i in range(len(self.RateGroupMemberOut)):
            if self.RateGroupMemberOut.is_connected(i):
                self.RateGroupMemberOut[i](self.contexts[i] if i < len(self.contexts) else 0)

    def CycleIn_overflow_hook(self, index: int, context: int) -> None:
        self.slips += 1
        self.RgCycleSlips.write(self.slips)
        self.CycleSlip(self.cycles)

    @event(Severity.WARNING_HI, "Rate group cycle slipped on cycle {}", id=0, throttle=5)
    def CycleSlip(self, cycle: U32) -> None: ...
