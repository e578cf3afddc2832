"""Parameters: ``GAIN = parameter(F32, default=1.0)``; read ``self.GAIN.value``.

Each parameter gets the commands ``<NAME>_PRM_SET`` and ``<NAME>_PRM_SAVE``, numbered in the command
opcode sequence as F Prime does. At start the component loads every parameter through ``prmGetOut``
(F Prime's ``loadParameters()``): a VALID answer is deserialized, anything else leaves the default
with status DEFAULT.

An F32 or F64 parameter holds a number: ``_PRM_SET`` answers VALIDATION_ERROR for NaN, an infinity
or (F32) a value past its range, and such a stored value loads as the default. F Prime itself takes
any IEEE bit pattern for an F32 parameter, NaN included; a NaN gain or set point is never meant,
and it would pass every later comparison silently (``NaN > limit`` is false), so fprimepy refuses
it where it comes in.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, overload

from fprimepy.core.fw import ParamValid

__all__ = ("ParamSpec", "Parameter", "parameter")


@dataclass(frozen=True)
class ParamSpec:
    """A parameter declared on a component class. ``id`` is relative to the base id."""

    type: Any
    default: Any
    id: int | None = None
    set_opcode: int | None = None
    save_opcode: int | None = None
    description: str = ""
    name: str = field(default="")

    def __set_name__(self, owner: type, name: str) -> None:
        object.__setattr__(self, "name", name)

    @overload
    def __get__(self, instance: None, owner: type) -> ParamSpec: ...
    @overload
    def __get__(self, instance: object, owner: type) -> Parameter: ...
    def __get__(self, instance: object | None, owner: type) -> ParamSpec | Parameter:
        if instance is None:
            return self
        raise AttributeError(f"parameter {self.name} is bound when the component is created")


def parameter(
    type: Any,
    *,
    default: Any,
    id: int | None = None,
    set_opcode: int | None = None,
    save_opcode: int | None = None,
    description: str = "",
) -> ParamSpec:
    """Declare a parameter of F Prime type ``type`` with a default value."""
    return ParamSpec(type, default, id, set_opcode, save_opcode, description)


class Parameter:
    """A parameter bound to a component instance: its current value and validity."""

    __slots__ = ("id", "spec", "valid", "value")

    def __init__(self, spec: ParamSpec, absolute_id: int) -> None:
        self.spec = spec
        self.id = absolute_id
        self.value: Any = spec.default
        self.valid = ParamValid.UNINIT

    def __repr__(self) -> str:
        return f"Parameter({self.spec.name}={self.value!r}, {self.valid.name})"
