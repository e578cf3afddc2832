"""Small real components shared by the core tests."""

from __future__ import annotations

from typing import Any

from fprimepy import (
    F32,
    U32,
    ActiveComponent,
    CmdResponse,
    CommandError,
    PassiveComponent,
    Port,
    QueuedComponent,
    Sched,
    Severity,
    async_input,
    command,
    event,
    guarded_input,
    output,
    parameter,
    sync_input,
    telemetry,
)


class Number(Port):
    value: int


class Double(Port, returns=int):
    value: int


class Doubler(PassiveComponent):
    """Sync and guarded inputs with return values; a port array."""

    @sync_input(Double, size=2)
    def double(self, index: int, value: int) -> int:
        return 2 * value + index

    @guarded_input(Double)
    def guarded_double(self, index: int, value: int) -> int:
        return 2 * value

    @guarded_input(Number)
    def reenter(self, index: int, value: int) -> None:
        self.loop(value)

    loop = output(Number)


class Sink(ActiveComponent):
    """Async inputs with each queue-full policy and priority."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.got: list[tuple[str, int]] = []
        self.hooked: list[int] = []

    @async_input(Number, queue_full="assert")
    def strict(self, index: int, value: int) -> None:
        self.got.append(("strict", value))

    @async_input(Number, queue_full="drop")
    def lossy(self, index: int, value: int) -> None:
        self.got.append(("lossy", value))

    @async_input(Number, queue_full="block")
    def blocking(self, index: int, value: int) -> None:
        self.got.append(("blocking", value))

    @async_input(Number, queue_full="hook")
    def hooked_in(self, index: int, value: int) -> None:
        self.got.append(("hooked", value))

    def hooked_in_overflow_hook(self, index: int, value: int) -> None:
        self.hooked.append(value)

    @async_input(Number, priority=10)
    def urgent(self, index: int, value: int) -> None:
        self.got.append(("urgent", value))

    @async_input(Number, size=3)
    def many(self, index: int, value: int) -> None:
        self.got.append((f"many[{index}]", value))

    @async_input(Number)
    def explode(self, index: int, value: int) -> None:
        raise RuntimeError(f"bad value {value}")


class Source(ActiveComponent):
    """Sends numbers out when told to."""

    out = output(Number, size=2)

    @async_input(Number)
    def go(self, index: int, value: int) -> None:
        for i in range(value):
            self.out(i)


class Box(QueuedComponent):
    """A queued component dispatched by its sync tick."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.got: list[int] = []

    @async_input(Number)
    def put(self, index: int, value: int) -> None:
        self.got.append(value)

    @sync_input(Sched)
    def tick(self, index: int, context: int) -> None:
        self.dispatch_current_messages()


class Thermostat(ActiveComponent):
    """Commands of every kind and outcome, events with throttling, telemetry, parameters."""

    SETPOINT = parameter(F32, default=20.0)

    Temperature = telemetry(F32, update="always")
    Mode = telemetry(U32, update="on_change")

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.updated: list[str] = []
        self.loaded = 0

    def parameter_updated(self, name: str) -> None:
        self.updated.append(name)

    def parameters_loaded(self) -> None:
        self.loaded += 1

    @command(kind="sync")
    def SET_MODE(self, mode: U32) -> None:
        if mode > 3:
            raise CommandError(CmdResponse.VALIDATION_ERROR, "mode must be 0..3")
        self.Mode.write(mode)

    @command(kind="guarded")
    def REPORT(self, value: F32) -> None:
        self.Temperature.write(value)

    @command(kind="async", priority=5)
    def HEAT(self, seconds: F32) -> None:
        self.Heating(seconds)

    @command(kind="async")
    def BUSY_NOW(self) -> CmdResponse:
        return CmdResponse.BUSY

    @command(kind="async")
    def CRASH(self) -> None:
        raise ZeroDivisionError("division by zero")

    @command(kind="async")
    async def SLOW(self, seconds: F32) -> None:
        await self.clock.sleep(seconds)
        self.Heating(seconds)

    @event(Severity.ACTIVITY_HI, "Heating for {.1f} s")
    def Heating(self, seconds: F32) -> None: ...

    @event(Severity.WARNING_LO, "Too cold: {}", throttle=2)
    def TooCold(self, value: F32) -> None: ...

    @event(Severity.WARNING_LO, "Too hot: {}", throttle=1, every=5.0)
    def TooHot(self, value: F32) -> None: ...
