"""Commands: ``@command`` handlers with typed, pydantic-validated arguments.

::

    @command(opcode=0x10, kind="async")
    def SET_GAIN(self, gain: F32) -> None:
        if gain < 0:
            raise CommandError(CmdResponse.VALIDATION_ERROR, "gain must not be negative")
        ...

A handler answers OK by returning ``None`` (or a :class:`~fprimepy.core.fw.CmdResponse`), and any
other response by raising :class:`~fprimepy.core.errors.CommandError`. An exception of any other
kind answers ``EXECUTION_ERROR`` and becomes a ``HandlerFault`` event. ``async def`` handlers (async
commands only) answer when they return.
"""

from __future__ import annotations

import enum
import inspect
import typing
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, TypeVar

import pydantic

from fprimepy.core.ports import QUEUE_FULL_POLICIES, QueueFullPolicy
from fprimepy.core.types import base_type, deserialize

__all__ = ("ArgumentError", "CommandKind", "CommandSpec", "command")

CommandKind = Literal["sync", "guarded", "async"]
F = TypeVar("F", bound=Callable[..., Any])


class ArgumentError(Exception):
    """Command arguments could not be used: ``format`` (shape, bytes) or ``validation`` (values)."""

    def __init__(self, kind: Literal["format", "validation"], message: str) -> None:
        self.kind = kind
        super().__init__(message)


@dataclass(frozen=True)
class CommandSpec:
    """A command declared on a component class. ``opcode`` is relative to the instance's base id."""

    mnemonic: str
    handler: Callable[..., Any]
    kind: CommandKind
    opcode: int | None = None
    priority: int = 0
    queue_full: QueueFullPolicy = "assert"
    arguments: tuple[tuple[str, Any], ...] = ()
    description: str = ""
    implicit: str = ""  # "set" / "save" for a parameter's generated commands

    def model(self) -> type[pydantic.BaseModel]:
        return _model_for(self)

    def decode(self, args: Any) -> dict[str, Any]:
        """Arguments as keyword arguments for the handler.

        ``args`` is a mapping of names to values, a sequence of values in order (strings as typed on
        a console are converted), or F Prime serialized bytes.

        Raises:
            ArgumentError: ``format`` for the wrong number or names of arguments or a bad buffer,
                ``validation`` for a value of the wrong type or out of range.
        """
        names = [n for n, _ in self.arguments]
        if isinstance(args, bytes | bytearray | memoryview):
            values: dict[str, Any] = {}
            data, offset = bytes(args), 0
            for name, annotation in self.arguments:
                try:
                    values[name], offset = deserialize(annotation, data, offset)
                except ValueError as exc:
                    raise ArgumentError("format", f"argument {name}: {exc}") from None
            if offset != len(data):
                raise ArgumentError(
                    "format", f"{len(data) - offset} bytes left after the arguments"
                )
        elif args is None:
            values = {}
        elif isinstance(args, Mapping):
            unknown = [k for k in args if k not in names]
            if unknown:
                raise ArgumentError(
                    "format", f"unknown argument {unknown[0]!r}; expected {_sig(names)}"
                )
            values = dict(args)
        elif isinstance(args, Sequence) and not isinstance(args, str):
            if len(args) != len(names):
                raise ArgumentError(
                    "format",
                    f"{self.mnemonic} takes {len(names)} argument(s) {_sig(names)}, got {len(args)}",
                )
            values = dict(zip(names, args, strict=True))
        else:
            raise ArgumentError(
                "format", f"arguments must be a list, a mapping or bytes, not {args!r}"
            )
        missing = [n for n in names if n not in values]
        if missing:
            raise ArgumentError(
                "format", f"missing argument {missing[0]!r}; expected {_sig(names)}"
            )
        for name, annotation in self.arguments:
            values[name] = _enum_from_name(annotation, values[name])
        try:
            model = self.model().model_validate(values)
        except pydantic.ValidationError as exc:
            first = exc.errors()[0]
            where = ".".join(str(p) for p in first["loc"])
            raise ArgumentError("validation", f"argument {where}: {first['msg']}") from None
        return {n: getattr(model, n) for n in names}


def _sig(names: list[str]) -> str:
    return "(" + ", ".join(names) + ")"


def _enum_from_name(annotation: Any, value: Any) -> Any:
    py = base_type(annotation)
    if isinstance(py, type) and issubclass(py, enum.Enum) and isinstance(value, str):
        for key in (value, value.upper()):
            if key in py.__members__:
                return py.__members__[key]
    return value


_MODELS: dict[CommandSpec, type[pydantic.BaseModel]] = {}


def _model_for(spec: CommandSpec) -> type[pydantic.BaseModel]:
    model = _MODELS.get(spec)
    if model is None:
        fields: dict[str, Any] = {name: (annotation, ...) for name, annotation in spec.arguments}
        model = pydantic.create_model(f"{spec.mnemonic}_Args", **fields)
        _MODELS[spec] = model
    return model


def handler_arguments(func: Callable[..., Any]) -> tuple[tuple[str, Any], ...]:
    """The ``(name, annotation)`` of a handler's parameters after ``self``."""
    hints = typing.get_type_hints(func, include_extras=True)
    params = list(inspect.signature(func).parameters.values())[1:]
    return tuple((p.name, hints.get(p.name, Any)) for p in params)


def command(
    opcode: int | None = None,
    *,
    kind: CommandKind = "sync",
    priority: int = 0,
    queue_full: QueueFullPolicy = "assert",
    mnemonic: str | None = None,
) -> Callable[[F], F]:
    """Declare the decorated method a command handler (its name is the mnemonic unless given)."""
    if kind not in ("sync", "guarded", "async"):
        raise ValueError(f"command kind must be sync, guarded or async, not {kind!r}")
    if queue_full not in QUEUE_FULL_POLICIES:
        raise ValueError(f"queue_full must be one of {', '.join(QUEUE_FULL_POLICIES)}")

    def decorate(func: F) -> F:
        func.__fprimepy_command__ = dict(  # type: ignore[attr-defined]
            mnemonic=mnemonic or func.__name__,
            kind=kind,
            opcode=opcode,
            priority=priority,
            queue_full=queue_full,
            description=inspect.cleandoc(func.__doc__ or "").split("\n\n")[0],
        )
        return func

    return decorate
