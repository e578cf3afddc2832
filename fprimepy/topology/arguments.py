"""Command arguments as text and bytes: the part of F Prime's command encoding that both the ground
system and on-board components (the sequencer) use.

:func:`split_arguments` cuts a command line into tokens with their columns (whitespace or commas
separate; ``"double quotes"`` keep spaces); :func:`convert_argument` turns one token into a value
of the argument's F Prime type (enum names, ``true``/``false``, ``0x`` integers, ranges checked);
:func:`encode_args` / :func:`decode_args` serialize a command's arguments.
"""

from __future__ import annotations

import enum
import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import pydantic

from fprimepy.core.types import base_type, deserialize, fw_type_of, serialize
from fprimepy.topology.dictionary import Arg, CommandDef

__all__ = (
    "Token",
    "convert_argument",
    "convert_values",
    "decode_args",
    "encode_args",
    "split_arguments",
)


@dataclass(frozen=True)
class Token:
    """A word of a command line and its 1-based column."""

    text: str
    col: int
    quoted: bool = False


def split_arguments(line: str, start_col: int = 1) -> list[Token]:
    """Tokens of ``line``; ``start_col`` is the column of ``line[0]`` in its file.

    Raises:
        ValueError: for an unterminated quote (``args[1]`` is the 0-based index of the quote).
    """
    tokens: list[Token] = []
    i, n = 0, len(line)
    while i < n:
        c = line[i]
        if c.isspace() or c == ",":
            i += 1
            continue
        if c == '"':
            j, out = i + 1, []
            while j < n and line[j] != '"':
                if line[j] == "\\" and j + 1 < n:
                    j += 1
                out.append(line[j])
                j += 1
            if j >= n:
                raise ValueError("unterminated string", i)
            tokens.append(Token("".join(out), start_col + i, True))
            i = j + 1
            continue
        j = i
        while j < n and not (line[j].isspace() or line[j] == ","):
            j += 1
        tokens.append(Token(line[i:j], start_col + i))
        i = j
    return tokens


_TRUE = {"true", "yes", "on", "1"}
_FALSE = {"false", "no", "off", "0"}


@functools.cache
def _adapter(annotation: Any) -> pydantic.TypeAdapter[Any]:
    return pydantic.TypeAdapter(annotation)


def convert_argument(arg: Arg, text: str) -> Any:
    """``text`` as a value of ``arg``'s type.

    Raises:
        ValueError: with a message saying what was expected.
    """
    t = fw_type_of(arg.type)
    py = base_type(arg.type)
    value: Any
    if isinstance(py, type) and issubclass(py, enum.IntEnum):
        # look members up by `is None`: the member of value 0 is falsy
        member = py.__members__.get(text)
        if member is None:
            folded = {name.casefold(): m for name, m in py.__members__.items()}
            member = folded.get(text.casefold())
        if member is None:
            try:
                member = py(int(text, 0))
            except ValueError:
                names = ", ".join(py.__members__)
                raise ValueError(f"{arg.name} must be one of {names}, not {text!r}") from None
        return member
    if t.is_string:
        value = text
    elif t.name == "bool":
        low = text.lower()
        if low not in _TRUE | _FALSE:
            raise ValueError(f"{arg.name} must be true or false, not {text!r}")
        return low in _TRUE
    elif t.name.startswith("F"):
        try:
            value = float(text)
        except ValueError:
            raise ValueError(f"{arg.name} must be a number ({t.name}), not {text!r}") from None
    else:
        try:
            value = int(text, 0)
        except ValueError:
            raise ValueError(f"{arg.name} must be an integer ({t.name}), not {text!r}") from None
    try:
        return _adapter(arg.type).validate_python(value)
    except pydantic.ValidationError as exc:
        msg = exc.errors()[0]["msg"]
        raise ValueError(f"{arg.name} ({arg.type_name}): {msg[0].lower()}{msg[1:]}") from None


def convert_values(command: CommandDef, values: Sequence[Any]) -> list[Any]:
    """Values for ``command``'s arguments: text converted, everything validated.

    Raises:
        ValueError: for the wrong number of values or a value that does not fit its type.
    """
    if len(values) != len(command.args):
        raise ValueError(
            f"{command.name} takes {len(command.args)} argument(s), got {len(values)}: "
            f"{command.signature}"
        )
    out = []
    for arg, value in zip(command.args, values, strict=True):
        if isinstance(value, str):
            out.append(convert_argument(arg, value))
            continue
        try:
            out.append(_adapter(arg.type).validate_python(value))
        except pydantic.ValidationError as exc:
            raise ValueError(f"{arg.name} ({arg.type_name}): {exc.errors()[0]['msg']}") from None
    return out


def encode_args(command: CommandDef, values: Sequence[Any]) -> bytes:
    """The serialized arguments (text converted and values validated first, see :func:`convert_values`)."""
    converted = convert_values(command, values)
    return b"".join(serialize(a.type, v) for a, v in zip(command.args, converted, strict=True))


def decode_args(args: Sequence[Arg], data: bytes, offset: int = 0) -> tuple[tuple[Any, ...], int]:
    values = []
    for a in args:
        value, offset = deserialize(a.type, data, offset)
        values.append(value)
    return tuple(values), offset
