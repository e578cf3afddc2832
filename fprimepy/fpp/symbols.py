"""Where each Python class lives in FPP: a module path from its Python package, and a unique name.

A class defined in ``components/svc/dispatcher.py`` and exported by ``components/svc/__init__.py``
lives in FPP module ``fprimepy.components.svc`` (the package that exports it); one that its package does not
export keeps its module's path (``fprimepy.components.mission.ports``). F Prime's own classes map to their
``Fw`` / ``Svc`` names.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from fprimepy.core.fw import (
    Cmd,
    CmdReg,
    CmdResponse,
    CmdResponsePort,
    Log,
    ParamValid,
    PrmGet,
    PrmSet,
    Sched,
    Severity,
    TimeGet,
    Tlm,
)
from fprimepy.core.types import module_path
from fprimepy.errors import InputError
from fprimepy.fpp.names import qualified

__all__ = ("FRAMEWORK_ENUMS", "FRAMEWORK_PORTS", "Symbols", "module_path")

FRAMEWORK_ENUMS: dict[type, tuple[str, ...]] = {
    CmdResponse: ("Fw", "CmdResponse"),
    Severity: ("Fw", "LogSeverity"),
    ParamValid: ("Fw", "ParamValid"),
}

FRAMEWORK_PORTS: dict[type, tuple[str, ...]] = {
    Cmd: ("Fw", "Cmd"),
    CmdReg: ("Fw", "CmdReg"),
    CmdResponsePort: ("Fw", "CmdResponse"),
    Log: ("Fw", "Log"),
    Tlm: ("Fw", "Tlm"),
    TimeGet: ("Fw", "Time"),
    PrmGet: ("Fw", "PrmGet"),
    PrmSet: ("Fw", "PrmSet"),
    Sched: ("Svc", "Sched"),
}


@dataclass
class Symbols:
    """The FPP qualified names given to Python classes, checked to be unique."""

    names: dict[type, tuple[str, ...]] = field(default_factory=dict)
    owners: dict[tuple[str, ...], type] = field(default_factory=dict)
    enums: dict[type[enum.IntEnum], tuple[str, ...]] = field(default_factory=dict)

    def name(self, cls: type, what: str) -> tuple[str, ...]:
        """The qualified name of ``cls`` (framework classes: their F Prime name)."""
        known = self.names.get(cls) or FRAMEWORK_ENUMS.get(cls) or FRAMEWORK_PORTS.get(cls)
        if known is not None:
            return known
        name = (*module_path(cls), cls.__name__)
        other = self.owners.get(name)
        if other is not None and other is not cls:
            raise InputError(
                f"{what} {cls.__module__}.{cls.__qualname__} and "
                f"{other.__module__}.{other.__qualname__} would both be FPP {'.'.join(name)}"
            )
        qualified(name, what)  # every part must be an FPP identifier
        self.names[cls] = name
        self.owners[name] = cls
        return name

    def enum(self, cls: type[enum.IntEnum]) -> str:
        """The FPP name of an enum, recorded so that its definition is exported."""
        if cls in FRAMEWORK_ENUMS:
            return qualified(FRAMEWORK_ENUMS[cls])
        name = self.name(cls, "enum")
        self.enums[cls] = name
        return qualified(name)
