"""What a component class declares, collected and checked when the class is defined.

:func:`build_model` walks the class and its bases in declaration order, numbers opcodes, event ids,
channel ids and parameter ids as FPP does (relative; the first is 0, then previous + 1; an explicit
value resets the counter), adds the implied special ports, and enforces F Prime's kind rules. Any
violation raises :class:`~fprimepy.core.errors.DefinitionError` naming the class and the item.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Literal

from fprimepy.core.commands import CommandSpec, handler_arguments
from fprimepy.core.errors import DefinitionError
from fprimepy.core.events import EventSpec, format_fields
from fprimepy.core.fw import (
    Cmd,
    CmdReg,
    CmdResponsePort,
    Log,
    PrmGet,
    PrmSet,
    Severity,
    TimeGet,
    Tlm,
)
from fprimepy.core.parameters import ParamSpec
from fprimepy.core.ports import InputSpec, OutputSpec
from fprimepy.core.telemetry import TelemetrySpec
from fprimepy.core.types import U32, fw_type_of

__all__ = ("ComponentModel", "Kind", "build_model")

Kind = Literal["passive", "queued", "active"]

FAULT_EVENT = "HandlerFault"
DROPPED_CHANNEL = "MsgsDropped"


@dataclass
class ComponentModel:
    """Everything a component class declares, numbered (relative ids) and checked."""

    kind: Kind
    inputs: dict[str, InputSpec] = field(default_factory=dict)
    outputs: dict[str, OutputSpec[Any]] = field(default_factory=dict)
    commands: dict[str, CommandSpec] = field(default_factory=dict)
    events: dict[str, EventSpec] = field(default_factory=dict)
    channels: dict[str, TelemetrySpec] = field(default_factory=dict)
    params: dict[str, ParamSpec] = field(default_factory=dict)

    @property
    def id_span(self) -> int:
        """How many ids the component needs above its base id (the largest relative id + 1)."""
        ids = [c.opcode or 0 for c in self.commands.values()]
        ids += [e.id or 0 for e in self.events.values()]
        ids += [t.id or 0 for t in self.channels.values()]
        ids += [p.id or 0 for p in self.params.values()]
        return max(ids, default=0) + 1

    def special(self, kind: str) -> str | None:
        """The name of the port of a special kind (``"command recv"``, ``"event"``, ...), if any."""
        for inp in self.inputs.values():
            if inp.special == kind:
                return inp.name
        for out in self.outputs.values():
            if out.special == kind:
                return out.name
        return None


class _Numbering:
    """FPP's relative numbering: previous + 1, an explicit value resets the counter."""

    def __init__(self, cls: str, what: str) -> None:
        self.next = 0
        self.used: dict[int, str] = {}
        self.cls, self.what = cls, what

    def take(self, explicit: int | None, owner: str) -> int:
        number = self.next if explicit is None else explicit
        if number in self.used:
            raise DefinitionError(
                f"{self.cls}: {self.what} {number:#x} of {owner} is already used by {self.used[number]}"
            )
        self.used[number] = owner
        self.next = number + 1
        return number


def _kind_of(value: Any) -> str | None:
    """Which kind of declaration ``value`` is (``None``: an ordinary attribute)."""
    if isinstance(getattr(value, "__fprimepy_input__", None), InputSpec):
        return "input port"
    if isinstance(value, OutputSpec):
        return "output port"
    if isinstance(value, TelemetrySpec):
        return "channel"
    if isinstance(value, ParamSpec):
        return "parameter"
    if callable(value) and hasattr(value, "__fprimepy_command__"):
        return "command"
    if callable(value) and hasattr(value, "__fprimepy_event__"):
        return "event"
    return None


def _explicit_id(value: Any) -> int | None:
    """The id or opcode a declaration gives itself (``None``: numbered in order)."""
    if isinstance(value, TelemetrySpec | ParamSpec):
        return value.id
    if isinstance(value, _Override):
        return _explicit_id(value.declaration)
    info = getattr(value, "__fprimepy_command__", None) or getattr(value, "__fprimepy_event__", {})
    explicit: int | None = info.get("opcode", info.get("id"))
    return explicit


@dataclass(frozen=True)
class _Override:
    """A plain method that overrides the handler of an inherited command."""

    declaration: Callable[..., Any]
    handler: Callable[..., Any]


def _declarations(cls: type) -> list[tuple[str, Any, int | None]]:
    """Every declaration of ``cls`` and its bases: ``(attribute, declaration, explicit id)``.

    Bases come first, in declaration order; an override keeps the place (so the id) of what it
    overrides and inherits its explicit id unless it gives one. A plain method may override the
    handler of an inherited input port or command; anything else that hides a declaration is an
    error naming both classes.
    """
    seen: dict[str, Any] = {}
    owner: dict[str, str] = {}
    explicit: dict[str, int | None] = {}
    for klass in reversed(cls.__mro__):
        for attr, raw in vars(klass).items():
            value = getattr(raw, "__fprimepy_declared__", raw)  # an emitter stands for its stub
            old = seen.get(attr)
            old_kind, new_kind = _kind_of(old), _kind_of(value)
            if isinstance(old, _Override):
                old_kind = "command"
            if old_kind is not None and new_kind != old_kind:
                value = _plain_override(cls, attr, old, old_kind, owner[attr], value, new_kind)
            if new_kind is not None or isinstance(value, _Override):
                own = _explicit_id(value) if new_kind is not None else None
                explicit[attr] = own if own is not None else explicit.get(attr)
                owner.setdefault(attr, klass.__name__)
            seen[attr] = value
    return [(attr, value, explicit.get(attr)) for attr, value in seen.items()]


def _plain_override(
    cls: type, attr: str, old: Any, old_kind: str, base: str, value: Any, new_kind: str | None
) -> Any:
    if new_kind is None and callable(value) and old_kind == "input port":
        return old  # the port stays; its handler is looked up by name on the instance
    if new_kind is None and callable(value) and old_kind == "command":
        declaration = old.declaration if isinstance(old, _Override) else old
        return _Override(declaration, value)
    what = f"a {new_kind}" if new_kind is not None else "a plain attribute"
    raise DefinitionError(
        f"{cls.__name__}: {attr} is {what} but overrides the {old_kind} {attr} of {base}; "
        f"redeclare it as a {old_kind}"
    )


def build_model(cls: type, kind: Kind) -> ComponentModel:
    name = cls.__name__
    model = ComponentModel(kind)
    opcodes = _Numbering(name, "opcode")
    event_ids = _Numbering(name, "event id")
    channel_ids = _Numbering(name, "channel id")
    param_ids = _Numbering(name, "parameter id")

    for attr, value, explicit in _declarations(cls):
        inp = getattr(value, "__fprimepy_input__", None)
        if isinstance(inp, InputSpec) and inp.name == attr:
            model.inputs[attr] = inp
        elif isinstance(value, OutputSpec):
            model.outputs[attr] = value
        elif isinstance(value, TelemetrySpec):
            model.channels[attr] = replace(value, id=channel_ids.take(explicit, f"channel {attr}"))
        elif isinstance(value, ParamSpec):
            _add_param(model, replace(value, id=explicit), opcodes, param_ids)
        elif isinstance(value, _Override) or (
            callable(value) and hasattr(value, "__fprimepy_command__")
        ):
            _add_command(name, model, value, explicit, opcodes)
        elif callable(value) and hasattr(value, "__fprimepy_event__"):
            info = dict(value.__fprimepy_event__)
            args = handler_arguments(value)
            for arg, annotation in args:
                _check_type(name, f"argument {arg} of event {attr}", annotation)
            if format_fields(info["format"]) != len(args):
                raise DefinitionError(
                    f"{name}: event {attr} has {len(args)} argument(s) but its format "
                    f"{info['format']!r} has {format_fields(info['format'])} field(s)"
                )
            info["id"] = event_ids.take(explicit, f"event {attr}")
            model.events[attr] = EventSpec(attr, arguments=args, **info)

    fault_id = event_ids.take(max(event_ids.used, default=-1) + 1, f"event {FAULT_EVENT}")
    model.events[FAULT_EVENT] = EventSpec(
        FAULT_EVENT,
        Severity.WARNING_HI,
        "{} raised {}",
        (("handler", str), ("error", str)),
        id=fault_id,
        description="A handler of this component raised an exception; the component keeps running.",
    )
    has_drop = any(
        i.kind == "async" and i.queue_full == "drop" for i in model.inputs.values()
    ) or any(c.kind == "async" and c.queue_full == "drop" for c in model.commands.values())
    if has_drop:
        drop_id = channel_ids.take(
            max(channel_ids.used, default=-1) + 1, f"channel {DROPPED_CHANNEL}"
        )
        model.channels[DROPPED_CHANNEL] = TelemetrySpec(
            U32, drop_id, "on_change", None, "Messages dropped by a full queue", DROPPED_CHANNEL
        )
    _add_special_ports(model)
    _check_kind_rules(cls, model)
    return model


def _add_command(
    cls: str,
    model: ComponentModel,
    value: Callable[..., Any] | _Override,
    explicit: int | None,
    opcodes: _Numbering,
) -> None:
    declaration, handler = (
        (value.declaration, value.handler) if isinstance(value, _Override) else (value, value)
    )
    info = dict(declaration.__fprimepy_command__)  # type: ignore[attr-defined]
    mnemonic = info.pop("mnemonic")
    info.pop("opcode")
    opcode = opcodes.take(explicit, f"command {mnemonic}")
    args = handler_arguments(declaration)
    names = [a for a, _ in args]
    if handler is not declaration and list(inspect.signature(handler).parameters)[1:] != names:
        given = list(inspect.signature(handler).parameters)[1:]
        raise DefinitionError(
            f"{cls}: {handler.__name__} overrides command {mnemonic} with other arguments "
            f"({', '.join(given) or 'none'} instead of {', '.join(names) or 'none'})"
        )
    for arg, annotation in args:
        _check_type(cls, f"argument {arg} of command {mnemonic}", annotation)
    model.commands[mnemonic] = CommandSpec(mnemonic, handler, opcode=opcode, arguments=args, **info)


def _add_param(
    model: ComponentModel, p: ParamSpec, opcodes: _Numbering, param_ids: _Numbering
) -> None:
    _check_type("parameter", p.name, p.type)
    model.params[p.name] = replace(p, id=param_ids.take(p.id, f"parameter {p.name}"))
    set_name, save_name = f"{p.name}_PRM_SET", f"{p.name}_PRM_SAVE"
    set_op = opcodes.take(p.set_opcode, f"command {set_name}")
    save_op = opcodes.take(
        p.save_opcode if p.save_opcode is not None else set_op + 1, f"command {save_name}"
    )
    pname = p.name

    def prm_set(self: Any, val: Any) -> Any:
        return self._prm_set(pname, val)

    def prm_save(self: Any) -> Any:
        return self._prm_save(pname)

    model.commands[set_name] = CommandSpec(
        set_name,
        prm_set,
        "sync",
        set_op,
        arguments=(("val", p.type),),
        implicit="set",
        description=f"Set parameter {pname}",
    )
    model.commands[save_name] = CommandSpec(
        save_name, prm_save, "sync", save_op, implicit="save", description=f"Save parameter {pname}"
    )


def _check_type(cls: str, what: str, annotation: Any) -> None:
    try:
        fw_type_of(annotation)
    except TypeError as exc:
        raise DefinitionError(f"{cls}: {what}: {exc}") from None


def _special_input(name: str, port: type, special: str, handler: Callable[..., Any]) -> InputSpec:
    return InputSpec(name, port, "sync", handler, special=special)


def _special_output(name: str, port: type, special: str) -> OutputSpec[Any]:
    return OutputSpec(port, 1, special, name)


def _add_special_ports(model: ComponentModel) -> None:
    from fprimepy.core.component import Component

    if model.commands:
        model.inputs["cmdIn"] = _special_input("cmdIn", Cmd, "command recv", Component._cmd_in)
        model.outputs["cmdRegOut"] = _special_output("cmdRegOut", CmdReg, "command reg")
        model.outputs["cmdResponseOut"] = _special_output(
            "cmdResponseOut", CmdResponsePort, "command resp"
        )
    model.outputs["logOut"] = _special_output("logOut", Log, "event")
    model.outputs["timeGetOut"] = _special_output("timeGetOut", TimeGet, "time get")
    if model.channels:
        model.outputs["tlmOut"] = _special_output("tlmOut", Tlm, "telemetry")
    if model.params:
        model.outputs["prmGetOut"] = _special_output("prmGetOut", PrmGet, "param get")
        model.outputs["prmSetOut"] = _special_output("prmSetOut", PrmSet, "param set")


def _check_kind_rules(cls: type, model: ComponentModel) -> None:
    name = cls.__name__
    for spec in model.inputs.values():
        returns = spec.port_type.__port_returns__
        is_coro = inspect.iscoroutinefunction(spec.handler)
        if spec.kind == "async":
            if model.kind == "passive":
                raise DefinitionError(
                    f"passive component {name} may not have async input port {spec.name!r}"
                )
            if returns is not None:
                raise DefinitionError(
                    f"{name}: async input port {spec.name!r} has a port type with a return value "
                    f"({spec.port_type.__name__})"
                )
            if spec.queue_full == "hook" and not hasattr(cls, f"{spec.name}_overflow_hook"):
                raise DefinitionError(
                    f"{name}: async input port {spec.name!r} has queue_full='hook' but no method "
                    f"{spec.name}_overflow_hook(index, ...)"
                )
            if is_coro and model.kind == "queued":
                raise DefinitionError(
                    f"queued component {name}: handler {spec.name!r} may not be async def"
                )
        elif is_coro:
            raise DefinitionError(
                f"{name}: {spec.kind} input port {spec.name!r} may not have an async def handler"
            )
    for cmd in model.commands.values():
        is_coro = inspect.iscoroutinefunction(cmd.handler)
        if cmd.kind == "async" and model.kind == "passive":
            raise DefinitionError(
                f"passive component {name} may not have async command {cmd.mnemonic!r}"
            )
        if is_coro and (cmd.kind != "async" or model.kind == "queued"):
            raise DefinitionError(
                f"{name}: only async commands of active components may be async def ({cmd.mnemonic!r})"
            )
    if model.kind in ("active", "queued"):
        has_async = any(i.kind == "async" for i in model.inputs.values()) or any(
            c.kind == "async" for c in model.commands.values()
        )
        if not has_async and not vars(cls).get("__fprimepy_abstract__", False):
            raise DefinitionError(
                f"{model.kind} component {name} must have an async input port or async command"
            )
