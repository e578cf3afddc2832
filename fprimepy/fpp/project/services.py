"""fprimepy's framework services as F Prime's own components, and the instances F Prime adds.

Each ``fprimepy.components.svc`` class maps onto the F Prime component that does the same job, keeping the
instance's name and base id; its ports are renamed where F Prime spells them differently. F Prime
needs a few instances fprimepy does without (the ground link, fatal handling, a text logger and
the timer that drives the rate groups): :func:`extra_instances` adds them at base ids above the
topology's own.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ("EXTRA_INSTANCES", "SERVICES", "ExtraInstance", "Service")


@dataclass(frozen=True)
class Service:
    """The F Prime component an fprimepy service maps onto."""

    fprime: str  # FPP qualified name: Svc.CommandDispatcher
    kind: str  # passive / active
    priority: int = 100
    queue_size: int = 10
    ports: dict[str, str] = field(default_factory=dict)  # fprimepy port -> F Prime port
    module: str = ""  # the F Prime module folder for MOD_DEPS (Svc/CmdDispatcher)


SERVICES: dict[str, Service] = {
    "fprimepy.components.svc.CommandDispatcher": Service(
        "Svc.CommandDispatcher", "active", 101, 20, module="Svc/CmdDispatcher"
    ),
    "fprimepy.components.svc.EventLogger": Service(
        "Svc.ActiveLogger", "active", 98, 10, module="Svc/ActiveLogger"
    ),
    "fprimepy.components.svc.TelemetryStore": Service(
        "Svc.TlmChan", "active", 97, 10, {"Run": "Run", "pktSend": "PktSend"}, "Svc/TlmChan"
    ),
    "fprimepy.components.svc.PrmDb": Service("Svc.PrmDb", "active", 96, 10, module="Svc/PrmDb"),
    "fprimepy.components.svc.TimeSource": Service(
        "Svc.PosixTime", "passive", module="Svc/PosixTime"
    ),
    "fprimepy.components.svc.RateGroupDriver": Service(
        "Svc.RateGroupDriver",
        "passive",
        ports={"cycleOut": "CycleOut"},
        module="Svc/RateGroupDriver",
    ),
    "fprimepy.components.svc.RateGroup": Service(
        "Svc.ActiveRateGroup",
        "active",
        120,
        10,
        {"CycleIn": "CycleIn", "RateGroupMemberOut": "RateGroupMemberOut"},
        "Svc/ActiveRateGroup",
    ),
    "fprimepy.components.svc.CmdSequencer": Service(
        "Svc.CmdSequencer",
        "active",
        100,
        10,
        {"comCmdOut": "comCmdOut", "cmdResponseIn": "cmdResponseIn"},
        "Svc/CmdSequencer",
    ),
}


@dataclass(frozen=True)
class ExtraInstance:
    """An instance F Prime needs that the fprimepy topology does not have."""

    role: str  # the key the deployment code uses
    name: str  # the preferred instance name (as in Ref)
    fprime: str
    kind: str = "passive"


EXTRA_INSTANCES: tuple[ExtraInstance, ...] = (
    ExtraInstance("comm", "comm", "Drv.TcpClient"),
    ExtraInstance("downlink", "downlink", "Svc.Framer"),
    ExtraInstance("uplink", "uplink", "Svc.Deframer"),
    ExtraInstance("staticMemory", "staticMemory", "Svc.StaticMemory"),
    ExtraInstance("uplinkBuffers", "uplinkBufferManager", "Svc.BufferManager"),
    ExtraInstance("fatalAdapter", "fatalAdapter", "Svc.AssertFatalAdapter"),
    ExtraInstance("fatalHandler", "fatalHandler", "Svc.FatalHandler"),
    ExtraInstance("textLogger", "textLogger", "Svc.PassiveTextLogger"),
    ExtraInstance("timer", "linuxTimer", "Svc.LinuxTimer"),
)
