"""F Prime's framework vocabulary: response codes, severities, time, records, and the standard ports."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

from fprimepy.core.ports import Port

__all__ = (
    "Cmd",
    "CmdReg",
    "CmdResponse",
    "CmdResponsePort",
    "EventRecord",
    "Log",
    "PacketType",
    "ParamValid",
    "PrmGet",
    "PrmSet",
    "Sched",
    "Severity",
    "Time",
    "TimeGet",
    "Tlm",
    "TlmRecord",
)


class PacketType(enum.IntEnum):
    """``ComCfg.Apid``: the packet descriptor (``FwPacketDescriptorType``, U16 in F Prime v4)."""

    FW_PACKET_COMMAND = 0
    FW_PACKET_TELEM = 1
    FW_PACKET_LOG = 2
    FW_PACKET_FILE = 3
    FW_PACKET_PACKETIZED_TLM = 4
    FW_PACKET_DP = 5
    FW_PACKET_IDLE = 6
    FW_PACKET_PARAM = 7
    FW_PACKET_HAND = 0xFE
    FW_PACKET_UNKNOWN = 0xFF
    SPP_IDLE_PACKET = 0x7FF


class CmdResponse(enum.IntEnum):
    """``Fw.CmdResponse``: how a command ended."""

    OK = 0
    INVALID_OPCODE = 1
    VALIDATION_ERROR = 2
    FORMAT_ERROR = 3
    EXECUTION_ERROR = 4
    BUSY = 5


class Severity(enum.IntEnum):
    """``Fw.LogSeverity``: the seven event severities."""

    FATAL = 1
    WARNING_HI = 2
    WARNING_LO = 3
    COMMAND = 4
    ACTIVITY_HI = 5
    ACTIVITY_LO = 6
    DIAGNOSTIC = 7


class ParamValid(enum.IntEnum):
    """``Fw.ParamValid``: the state of a parameter value."""

    UNINIT = 0
    VALID = 1
    INVALID = 2
    DEFAULT = 3


@dataclass(frozen=True, order=True)
class Time:
    """``Fw.Time``: seconds and microseconds since the time base's epoch."""

    seconds: int = 0
    useconds: int = 0
    base: int = 2  # TB_WORKSTATION_TIME (TB_PROC_TIME is 1)
    context: int = 0

    @classmethod
    def from_float(cls, t: float, *, base: int = 2) -> Time:
        micros = round(t * 1_000_000)  # round the whole first: 8.99999999 s is 9.000000 s
        return cls(micros // 1_000_000, micros % 1_000_000, base)

    def __float__(self) -> float:
        return self.seconds + self.useconds / 1_000_000

    def __str__(self) -> str:
        return f"{self.seconds}.{self.useconds:06d}"


@dataclass(frozen=True)
class EventRecord:
    """One emitted event, as it travels on a ``Log`` port: ids, time, severity, arguments and text."""

    id: int
    instance: str
    name: str
    severity: Severity
    time: Time
    args: tuple[Any, ...]
    text: str

    @property
    def qualified_name(self) -> str:
        return f"{self.instance}.{self.name}"


@dataclass(frozen=True)
class TlmRecord:
    """One telemetry update, as it travels on a ``Tlm`` port."""

    id: int
    instance: str
    name: str
    time: Time
    value: Any = field(compare=False)

    @property
    def qualified_name(self) -> str:
        return f"{self.instance}.{self.name}"


class Cmd(Port):
    """``Fw.Cmd``: a command to a component (arguments already decoded, or raw bytes)."""

    opcode: int
    seq: int
    args: Any


class CmdReg(Port):
    """``Fw.CmdReg``: a component registers one of its opcodes with the dispatcher."""

    opcode: int


class CmdResponsePort(Port):
    """``Fw.CmdResponse``: a component answers a command."""

    opcode: int
    seq: int
    response: CmdResponse


class Log(Port):
    """``Fw.Log``: an event."""

    record: EventRecord


class Tlm(Port):
    """``Fw.Tlm``: a telemetry update."""

    record: TlmRecord


class TimeGet(Port, returns=Time):
    """``Fw.Time``: ask the time source for the current time."""


class PrmGet(Port, returns=tuple):
    """``Fw.PrmGet``: read a parameter's serialized value; returns ``(ParamValid, bytes)``."""

    id: int


class PrmSet(Port):
    """``Fw.PrmSet``: store a parameter's serialized value."""

    id: int
    value: bytes


class Sched(Port):
    """``Svc.Sched``: a rate-group tick; ``context`` is the driver's cycle count or a user value."""

    context: int
