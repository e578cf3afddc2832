"""The ports of the mission control system (thesis §3.3-3.4), declared once."""

from __future__ import annotations

from fprimepy import U8, U32, Port, String

__all__ = (
    "ACT_START",
    "ACT_STARTED",
    "ACT_STOP",
    "ACT_STOPPED",
    "CTRL_PAUSE",
    "CTRL_RESET",
    "CTRL_START",
    "Act",
    "Callback",
    "EnvSet",
    "ExeCtrl",
    "Move",
    "Signal",
    "SimControl",
    "Wake",
)

CTRL_START, CTRL_PAUSE, CTRL_RESET = 0, 1, 2
ACT_START, ACT_STARTED, ACT_STOP, ACT_STOPPED = 0, 1, 2, 3


class SimControl(Port):
    """SimManager -> every controller: 0 start, 1 pause, 2 reset."""

    control: U8


class EnvSet(Port):
    """EnvManager -> every executor: one sensed proposition's new value."""

    sensor: String[40]
    value: bool


class ExeCtrl(Port):
    """Controller -> executor: 0 start, 1 pause, 2 reset."""

    control: U8


class Wake(Port):
    """Controller -> executor: take one step."""

    cycle: U32


class Callback(Port):
    """Executor -> controller: the step is done."""

    cycle: U32


class Act(Port, returns=bool):
    """Executor -> action: 0 start, 1 has it finished?, 2 stop, 3 has it stopped?"""

    flag: U8


class Move(Port, returns=bool):
    """Executor -> Move: the Act protocol with the target region (a piece name)."""

    flag: U8
    region: String[40]


class Signal(Port):
    """Robot A -> robot B: a collaboration signal; ``region`` carries a value ("" for a plain wake-up)."""

    name: String[40]
    value: bool
    region: String[40]
