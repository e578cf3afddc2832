"""Python annotations as FPP types, Python values as FPP literals, IntEnums as FPP enums.

``U8``..``U64``, ``I8``..``I64``, ``F32``, ``F64`` and ``bool`` keep their names; ``String[n]`` is
``string size n`` (plain ``str``: ``string size 80``, as the runtime serializes it); plain ``int`` is
``I64`` and ``float`` is ``F64``; an ``enum.IntEnum`` subclass is an FPP enum (representation I32,
as the runtime serializes it) defined in its Python package's module.
"""

from __future__ import annotations

import enum
import math
from typing import Any

from fprimepy.core.types import base_type, fw_type_of
from fprimepy.fpp.names import annotation, ident, string_literal
from fprimepy.fpp.symbols import Symbols

__all__ = ("enum_definition", "fpp_type", "literal")

_INTEGERS = frozenset({"U8", "U16", "U32", "U64", "I8", "I16", "I32", "I64"})


def _enum_class(annotation: Any) -> type[enum.IntEnum] | None:
    py = base_type(annotation)
    return py if isinstance(py, type) and issubclass(py, enum.IntEnum) else None


def fpp_type(annotation: Any, symbols: Symbols) -> str:
    """The FPP type name of an annotation.

    Raises:
        TypeError: if the annotation has no F Prime equivalent.
    """
    enum_cls = _enum_class(annotation)
    if enum_cls is not None:
        return symbols.enum(enum_cls)
    t = fw_type_of(annotation)
    return f"string size {t.size}" if t.is_string else t.name


def literal(annotation: Any, value: Any, symbols: Symbols) -> str | None:
    """``value`` as an FPP literal of the annotation's type; ``None`` if FPP cannot write it."""
    enum_cls = _enum_class(annotation)
    if enum_cls is not None:
        try:
            member = enum_cls(value) if not isinstance(value, str) else enum_cls[value]
        except (ValueError, KeyError):
            return None
        return f"{symbols.enum(enum_cls)}.{ident(member.name, 'enum constant')}"
    t = fw_type_of(annotation)
    if t.is_string:
        return string_literal(str(value))
    if t.name == "bool":
        return "true" if value else "false"
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    if t.name in _INTEGERS:
        if isinstance(value, float) and not value.is_integer():
            return None
        return str(int(value))
    number = float(value)
    if not math.isfinite(number):
        return None
    return repr(number)


def enum_definition(cls: type[enum.IntEnum], name: str, indent: str) -> list[str]:
    """The FPP definition of an IntEnum (its members and values, in declaration order)."""
    members = ", ".join(f"{ident(m.name, 'enum constant')} = {int(m)}" for m in cls)
    doc = str(vars(cls).get("__doc__") or "").strip().split("\n\n")[0]
    return [*annotation(doc, indent), f"{indent}enum {ident(name, 'enum')} {{ {members} }}"]
