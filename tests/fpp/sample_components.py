"""Components for the export tests: names that are FPP keywords, a Python-only port type, every
async option, explicit ids and opcodes, throttled events and string parameters."""

from __future__ import annotations

import enum
from typing import Any

from fprimepy import (
    F32,
    U16,
    U32,
    ActiveComponent,
    PassiveComponent,
    Port,
    Severity,
    String,
    async_input,
    command,
    event,
    output,
    parameter,
    telemetry,
)


class Mode(enum.IntEnum):
    """How a probe samples."""

    IDLE = 0
    on = 1


class Reading(Port):
    """A sensor reading."""

    time: U32
    size: U16
    value: F32


class Blob(Port):
    """A Python object: no FPP equivalent, so exported as a serial port."""

    payload: Any


class Probe(ActiveComponent):
    """A probe whose names are FPP keywords."""

    readingOut = output(Reading, size=2)
    blobOut = output(Blob)

    LABEL = parameter(String[20], default='probe "one"', description="Shown on the ground")
    GAIN = parameter(F32, default=1.5, id=4, set_opcode=0x20)
    Level = telemetry(F32, id=0x10, update="on_change", format="{.2f}")

    @async_input(Reading, size=2, priority=5, queue_full="drop")
    def readingIn(self, index: int, time: int, size: int, value: float) -> None:
        self.Level.write(value)

    @async_input(Blob, queue_full="block")
    def blobIn(self, index: int, payload: Any) -> None:
        self.Read(0, 0)

    @command(opcode=0x30, kind="async", priority=7, queue_full="hook")
    def SET(self, id: U32, type: Mode) -> None:
        """Set the mode of sensor ``id``."""

    def SET_overflow_hook(self, *args: Any) -> None:
        self.Read(0, 0)

    @event(Severity.WARNING_LO, "Reading {} of size {x}", throttle=2, every=1.5)
    def Read(self, time: U32, size: U16) -> None: ...


class Gauge(PassiveComponent):
    """Formats a U32 as a float: Python accepts it, FPP does not (what ``--check`` is for)."""

    @event(Severity.ACTIVITY_LO, "Pressure {.2f}")
    def Pressure(self, value: U32) -> None: ...
