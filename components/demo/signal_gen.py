"""A signal generator (in the spirit of F Prime Ref's ``SignalGen``), driven by a rate group."""

from __future__ import annotations

import enum
import math
from typing import Any

from fprimepy import (
    F32,
    ActiveComponent,
    Port,
    Severity,
    async_input,
    command,
    event,
    output,
    parameter,
    telemetry,
)
from fprimepy.core.fw import Sched

__all__ = ("SignalGen", "SignalType", "Value")


class SignalType(enum.IntEnum):
    SINE = 0
    SQUARE = 1
    TRIANGLE = 2


class Value(Port):
    """One sample of a signal."""

    value: F32


class SignalGen(ActiveComponent):
    """On every ``schedIn`` tick while running, computes the next sample and sends it out."""

    valueOut = output(Value)

    FREQUENCY = parameter(F32, default=0.5, id=0, description="Hz")
    AMPLITUDE = parameter(F32, default=1.0, id=1)

    Output = telemetry(F32, id=0, format="{.3f}")
    Type = telemetry(SignalType, id=1, update="on_change")
    Running = telemetry(bool, id=2, update="on_change")

    def __init__(self, name: str, *, sample_rate: float = 10.0, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.sample_rate = sample_rate
        self.kind_of_signal = SignalType.SINE
        self.running = True
        self.samples = 0

    def on_start(self) -> None:
        self.Type.write(self.kind_of_signal)
        self.Running.write(self.running)

    @async_input(Sched, queue_full="drop")
    def schedIn(self, index: int, context: int) -> None:
        if not self.running:
            return
        t = self.samples / self.sample_rate
        phase = (t * self.FREQUENCY.value) % 1.0
        if self.kind_of_signal is SignalType.SINE:
            shape = math.sin(2 * math.pi * phase)
        elif self.kind_of_signal is SignalType.SQUARE:
            shape = 1.0 if phase < 0.5 else -1.0
        else:
            shape = 4 * abs(phase - 0.5) - 1.0
        value = self.AMPLITUDE.value * shape
        self.samples += 1
        self.Output.write(value)
        if self.valueOut.is_connected():
            self.valueOut(value)

    @command(opcode=0x10, kind="async")
    def SignalGen_Toggle(self) -> None:
        """Start or stop generating."""
        self.running = not self.running
        self.Running.write(self.running)
        self.Toggled(self.running)

    @command(kind="async")
    def SignalGen_Settings(self, frequency: F32, amplitude: F32, type: SignalType) -> None:
        """Set frequency (Hz), amplitude and shape."""
        if frequency <= 0:
            from fprimepy import CmdResponse, CommandError

            raise CommandError(CmdResponse.VALIDATION_ERROR, "frequency must be positive")
        self.FREQUENCY.value, self.AMPLITUDE.value = frequency, amplitude
        self.kind_of_signal = type
        self.Type.write(type)
        self.SettingsChanged(frequency, amplitude, type)

    @event(Severity.ACTIVITY_HI, "Set frequency {.2f} Hz, amplitude {.2f}, shape {}", id=0)
    def SettingsChanged(self, frequency: F32, amplitude: F32, type: SignalType) -> None: ...

    @event(Severity.ACTIVITY_HI, "Signal generation running: {}", id=1)
    def Toggled(self, running: bool) -> None: ...
