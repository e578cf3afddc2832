"""A component that relays a sync call, to build a cycle of synchronous calls."""

from __future__ import annotations

from fprimepy import PassiveComponent, Sched, output, sync_input


class Relay(PassiveComponent):
    out = output(Sched)

    @sync_input(Sched)
    def inp(self, index: int, context: int) -> None:
        self.out(context)


class FailsToStart(PassiveComponent):
    def on_start(self) -> None:
        raise OSError("no device")
