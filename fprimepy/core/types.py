"""F Prime's serializable types as Python type annotations, and their big-endian serialization.

Write ``U32``, ``F32``, ``String[40]`` ... in port, command, event, telemetry and parameter signatures.
Each is an ``Annotated`` alias: pydantic validates its range, :func:`fw_type_of` tells the F Prime
type name, and :func:`serialize` / :func:`deserialize` write and read F Prime's wire format
(big-endian; strings as a U16 length then UTF-8 bytes; enums as I32, bool as one byte: 0xFF true,
0x00 false, as F Prime's ``FW_SERIALIZE_TRUE_VALUE`` / ``FW_SERIALIZE_FALSE_VALUE``).

Plain ``int`` is ``I64``, ``float`` is ``F64``, ``str`` is ``string size 80``, an ``enum.IntEnum``
subclass is an F Prime enum.
"""

from __future__ import annotations

import enum
import math
import struct
import sys
from dataclasses import dataclass
from typing import Annotated, Any, get_args, get_origin

from annotated_types import Interval, MaxLen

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
    "FwType",
    "String",
    "deserialize",
    "float_problem",
    "fw_type_of",
    "module_path",
    "qualified_type_name",
    "serialize",
)


@dataclass(frozen=True)
class FwType:
    """The F Prime type behind an annotation: its FPP name and struct format (``""`` for strings)."""

    name: str
    fmt: str = ""
    size: int = 0  # strings: the maximum length

    @property
    def is_string(self) -> bool:
        return self.name == "string"


def _int(name: str, fmt: str, lo: int, hi: int) -> Any:
    return Annotated[int, Interval(ge=lo, le=hi), FwType(name, fmt)]


U8 = _int("U8", ">B", 0, 2**8 - 1)
U16 = _int("U16", ">H", 0, 2**16 - 1)
U32 = _int("U32", ">I", 0, 2**32 - 1)
U64 = _int("U64", ">Q", 0, 2**64 - 1)
I8 = _int("I8", ">b", -(2**7), 2**7 - 1)
I16 = _int("I16", ">h", -(2**15), 2**15 - 1)
I32 = _int("I32", ">i", -(2**31), 2**31 - 1)
I64 = _int("I64", ">q", -(2**63), 2**63 - 1)
F32 = Annotated[float, FwType("F32", ">f")]
F64 = Annotated[float, FwType("F64", ">d")]


class _Sized(type):
    """``String[40]`` as a value (``telemetry(String[40])``), which type checkers read here too."""

    def __getitem__(cls, size: int) -> Any:
        return Annotated[str, MaxLen(size), FwType("string", "", size)]


class String(metaclass=_Sized):
    """``String[40]``: an F Prime ``string size 40``; ``str`` to mypy with ``fprimepy.mypy_plugin``."""


_PLAIN: dict[Any, FwType] = {
    int: FwType("I64", ">q"),
    float: FwType("F64", ">d"),
    bool: FwType("bool", ">?"),
    str: FwType("string", "", 80),
}


def fw_type_of(annotation: Any) -> FwType:
    """The F Prime type of an annotation (``U32``, ``bool``, an ``IntEnum`` subclass ...).

    Raises:
        TypeError: if the annotation has no F Prime equivalent.
    """
    if get_origin(annotation) is Annotated:
        for meta in get_args(annotation)[1:]:
            if isinstance(meta, FwType):
                return meta
        return fw_type_of(get_args(annotation)[0])
    if isinstance(annotation, type) and issubclass(annotation, enum.IntEnum):
        return FwType(annotation.__name__, ">i")
    if annotation in _PLAIN:
        return _PLAIN[annotation]
    raise TypeError(f"{annotation!r} is not an F Prime serializable type")


def base_type(annotation: Any) -> Any:
    """The Python type under an annotation (``int`` for ``U32``)."""
    if get_origin(annotation) is Annotated:
        return get_args(annotation)[0]
    return annotation


BOOL_TRUE, BOOL_FALSE = b"\xff", b"\x00"


def serialize(annotation: Any, value: Any) -> bytes:
    """``value`` in F Prime's big-endian wire format for the type ``annotation``."""
    t = fw_type_of(annotation)
    if t.is_string:
        data = str(value).encode("utf-8")[: t.size or None]
        return struct.pack(">H", len(data)) + data
    if t.name == "bool":  # F Prime: FW_SERIALIZE_TRUE_VALUE 0xFF, FW_SERIALIZE_FALSE_VALUE 0x00
        return BOOL_TRUE if value else BOOL_FALSE
    return struct.pack(t.fmt, int(value) if t.fmt == ">i" else value)


def deserialize(annotation: Any, data: bytes, offset: int = 0) -> tuple[Any, int]:
    """Read a value of type ``annotation`` at ``offset``; returns it and the offset after it.

    Raises:
        ValueError: if ``data`` is too short or the value is not valid for the type.
    """
    t = fw_type_of(annotation)
    try:
        if t.is_string:
            (length,) = struct.unpack_from(">H", data, offset)
            start = offset + 2
            if start + length > len(data):
                raise ValueError(f"string of {length} bytes runs past the end of the buffer")
            return data[start : start + length].decode("utf-8"), start + length
        (value,) = struct.unpack_from(t.fmt if t.name != "bool" else ">B", data, offset)
    except struct.error as exc:
        raise ValueError(f"buffer too short for {t.name} at byte {offset}") from exc
    if t.name == "bool":
        if value not in (0x00, 0xFF):
            raise ValueError(f"bool at byte {offset} is {value:#04x}, neither 0xff (true) nor 0x00")
        return value == 0xFF, offset + 1
    py = base_type(annotation)
    if isinstance(py, type) and issubclass(py, enum.IntEnum):
        value = py(value)
    return value, offset + struct.calcsize(t.fmt)


#: the largest finite F32
F32_MAX = 3.4028234663852886e38


def float_problem(annotation: Any, value: Any) -> str | None:
    """Why ``value`` is no number for the F32/F64 type ``annotation`` (``None`` when it is one, or
    when the type is not a float): NaN and infinities, and an F32 past its range.

    F Prime's F32/F64 carry any IEEE bit pattern, NaN included; fprimepy refuses them where a
    number is meant (a parameter's value: its ``_PRM_SET`` answers VALIDATION_ERROR).
    """
    t = fw_type_of(annotation)
    if t.name not in ("F32", "F64") or not isinstance(value, int | float):
        return None
    try:
        number = float(value)
    except OverflowError:
        return f"{t.name} out of range"
    if not math.isfinite(number):
        return "not a finite number"
    if t.name == "F32" and abs(number) > F32_MAX:
        return "out of F32 range"
    return None


def module_path(cls: type) -> tuple[str, ...]:
    """The module a type is known by: its Python package if that exports it, else its module.

    Both dictionaries and the FPP export name user types (enums, ports) this way, so that
    ``fprimepy dict`` and ``fpp-to-dict`` on the export agree.
    """
    parts = tuple(cls.__module__.split("."))
    if len(parts) > 1:
        package = sys.modules.get(".".join(parts[:-1]))
        if package is not None and getattr(package, cls.__name__, None) is cls:
            return parts[:-1]
    return parts


def qualified_type_name(cls: type) -> str:
    """``module_path(cls)`` and the class name, dotted (``fprimepy.components.demo.SignalType``)."""
    return ".".join((*module_path(cls), cls.__name__))
