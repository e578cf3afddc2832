"""The component model: kinds, ports, commands, events, telemetry, parameters, types and clocks."""

from fprimepy.core.clock import Clock, RealClock, VirtualClock
from fprimepy.core.commands import CommandSpec, command
from fprimepy.core.component import ActiveComponent, Component, PassiveComponent, QueuedComponent
from fprimepy.core.errors import (
    CommandError,
    DefinitionError,
    GuardReentryError,
    PortError,
    QueueFullError,
    UnconnectedPortError,
)
from fprimepy.core.events import EventSpec, event
from fprimepy.core.fw import (
    Cmd,
    CmdReg,
    CmdResponse,
    CmdResponsePort,
    EventRecord,
    Log,
    ParamValid,
    PrmGet,
    PrmSet,
    Sched,
    Severity,
    Time,
    TimeGet,
    Tlm,
    TlmRecord,
)
from fprimepy.core.parameters import ParamSpec, parameter
from fprimepy.core.ports import Port, async_input, guarded_input, output, sync_input
from fprimepy.core.queue import QueueStatistics
from fprimepy.core.telemetry import TelemetrySpec, telemetry
from fprimepy.core.types import F32, F64, I8, I16, I32, I64, U8, U16, U32, U64, String

__all__ = (
    "F32",
    "F64",
    "I8",
    "I16",
    "I32",
    "I64",
    "U8",
    "U16",
    "U32",
    "U64",
    "ActiveComponent",
    "Clock",
    "Cmd",
    "CmdReg",
    "CmdResponse",
    "CmdResponsePort",
    "CommandError",
    "CommandSpec",
    "Component",
    "DefinitionError",
    "EventRecord",
    "EventSpec",
    "GuardReentryError",
    "Log",
    "ParamSpec",
    "ParamValid",
    "PassiveComponent",
    "Port",
    "PortError",
    "PrmGet",
    "PrmSet",
    "QueueFullError",
    "QueueStatistics",
    "QueuedComponent",
    "RealClock",
    "Sched",
    "Severity",
    "String",
    "TelemetrySpec",
    "Time",
    "TimeGet",
    "Tlm",
    "TlmRecord",
    "UnconnectedPortError",
    "VirtualClock",
    "async_input",
    "command",
    "event",
    "guarded_input",
    "output",
    "parameter",
    "sync_input",
    "telemetry",
)
