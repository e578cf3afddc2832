"""Global control (SimManager, EnvManager) and the per-robot Controller (thesis §3.3.2, §3.4.1)."""

from __future__ import annotations

import enum
from collections.abc import Sequence
from typing import Any

from fprimepy import (
    F32,
    U32,
    ActiveComponent,
    CmdResponse,
    CommandError,
    PassiveComponent,
    Severity,
    String,
    async_input,
    command,
    event,
    output,
    parameter,
)
from fprimepy.components.mission.ports import (
    CTRL_PAUSE,
    CTRL_RESET,
    CTRL_START,
    Callback,
    EnvSet,
    ExeCtrl,
    SimControl,
    Wake,
)

__all__ = ("Controller", "EnvManager", "SimManager", "sensor_enum")

MAX_ROBOTS = 8


class SimManager(PassiveComponent):
    """START / PAUSE / RESET every robot: broadcast on ``simControlOut[i]`` to each controller."""

    simControlOut = output(SimControl, size=MAX_ROBOTS)

    def __init__(self, name: str, *, autostart: float | None = None, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.autostart = autostart

    def on_start(self) -> None:
        if self.autostart is not None:
            self.spawn(self._start_later(self.autostart), name="autostart")

    async def _start_later(self, delay: float) -> None:
        await self.clock.sleep(delay)
        self._broadcast(CTRL_START)

    def _broadcast(self, control: int) -> None:
        for i in range(len(self.simControlOut)):
            if self.simControlOut.is_connected(i):
                self.simControlOut[i](control)

    @command(opcode=0)
    def START(self) -> None:
        """Start every robot's mission."""
        self._broadcast(CTRL_START)

    @command(opcode=1)
    def PAUSE(self) -> None:
        """Pause every robot."""
        self._broadcast(CTRL_PAUSE)

    @command(opcode=2)
    def RESET(self) -> None:
        """Reset every robot to before its start."""
        self._broadcast(CTRL_RESET)


def sensor_enum(sensors: Sequence[str]) -> type[enum.IntEnum]:
    """The F Prime enum ``EnvSensor`` of a mission's sensors (the argument type of ``SET_ENV``)."""
    if not sensors:
        raise ValueError("a mission without sensors has no EnvSensor enum")
    return enum.IntEnum("EnvSensor", [(s, i) for i, s in enumerate(sensors)])  # type: ignore[return-value]


class EnvManager(PassiveComponent):
    """Sets one sensed proposition for every robot: broadcast on ``envSetOut[i]`` to each executor.

    ``SET_ENV(sensor, value)`` takes the sensor's name; a generated mission subclasses this with an
    ``EnvSensor`` enum argument (see :func:`sensor_enum`) so ground systems can offer the names.
    """

    envSetOut = output(EnvSet, size=MAX_ROBOTS)

    def __init__(self, name: str, *, sensors: Sequence[str] = (), **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.sensors = tuple(sensors)

    def set_sensor(self, sensor: str, value: bool) -> None:
        if self.sensors and sensor not in self.sensors:
            raise CommandError(CmdResponse.VALIDATION_ERROR, f"unknown sensor {sensor!r}")
        for i in range(len(self.envSetOut)):
            if self.envSetOut.is_connected(i):
                self.envSetOut[i](sensor, value)
        self.ENV_SET(sensor, value)

    @command(opcode=0)
    def SET_ENV(self, sensor: String[40], value: bool) -> None:
        """Set a sensed proposition for every robot."""
        self.set_sensor(sensor, value)

    @event(Severity.ACTIVITY_HI, "Environment: {} = {}", id=0)
    def ENV_SET(self, sensor: String[40], value: bool) -> None: ...


class Controller(ActiveComponent):
    """One robot's run state: starts, pauses and resets its executor and paces its wake-ups.

    While running it wakes the executor, waits for its callback, then wakes it again ``PERIOD``
    seconds later (the thesis's 0.5 s cycle). Environment changes do not wait for this: the executor
    handles them when they arrive.
    """

    exeCtrlOut = output(ExeCtrl)
    wakeOut = output(Wake)

    PERIOD = parameter(F32, default=0.5, id=0, description="seconds between wake-ups")

    def __init__(self, name: str, *, mission: str = "", **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.mission = mission or name
        self.running = False
        self.cycle = 0
        self._waiting = False

    def on_start(self) -> None:
        self.spawn(self._pace(), name="pace")

    async def _pace(self) -> None:
        while True:
            await self.clock.sleep(float(self.PERIOD.value))
            if self.running and not self._waiting and self.wakeOut.is_connected():
                self.cycle += 1
                self._waiting = True
                self.wakeOut(self.cycle)

    def control(self, control: int) -> None:
        if control == CTRL_START:
            self.running = True
        elif control in (CTRL_PAUSE, CTRL_RESET):
            self.running = False
        self._waiting = False
        self.exeCtrlOut(control)
        self.CONTROL_SENT(self.mission, control)

    @async_input(SimControl)
    def simControlIn(self, index: int, control: int) -> None:
        self.control(control)

    @async_input(Callback)
    def callbackIn(self, index: int, cycle: int) -> None:
        self._waiting = False

    @command(kind="async")
    def START(self) -> None:
        """Start this robot."""
        self.control(CTRL_START)

    @command(kind="async")
    def PAUSE(self) -> None:
        """Pause this robot."""
        self.control(CTRL_PAUSE)

    @command(kind="async")
    def RESET(self) -> None:
        """Reset this robot."""
        self.control(CTRL_RESET)

    @event(Severity.DIAGNOSTIC, "[{}] control {} sent to the executor", id=0)
    def CONTROL_SENT(self, mission: String[40], control: U32) -> None: ...
