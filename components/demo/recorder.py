"""A queued component: samples queue up and are handled when the rate group ticks it."""

from __future__ import annotations

from typing import Any

from fprimepy import (
    F32,
    U32,
    QueuedComponent,
    Severity,
    async_input,
    command,
    event,
    sync_input,
    telemetry,
)
from fprimepy.components.demo.signal_gen import Value
from fprimepy.core.fw import Sched

__all__ = ("Recorder",)


class Recorder(QueuedComponent):
    """Keeps statistics of the samples it receives; ``schedIn`` dispatches its queue."""

    Samples = telemetry(U32, id=0)
    Peak = telemetry(F32, id=1, update="on_change", format="{.3f}")

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.count = 0
        self.peak = 0.0

    @async_input(Value, queue_full="drop")
    def valueIn(self, index: int, value: float) -> None:
        self.count += 1
        if abs(value) > self.peak:
            self.peak = abs(value)
            self.Peak.write(self.peak)

    @sync_input(Sched)
    def schedIn(self, index: int, context: int) -> None:
        if self.dispatch_current_messages():
            self.Samples.write(self.count)

    @command(opcode=0, kind="async")
    def Recorder_Reset(self) -> None:
        """Forget the statistics (handled at the next tick)."""
        self.count, self.peak = 0, 0.0
        self.Reset()

    @event(Severity.ACTIVITY_LO, "Recorder statistics reset", id=0)
    def Reset(self) -> None: ...
