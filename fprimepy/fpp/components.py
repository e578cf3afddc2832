"""A component class as an FPP component definition, every id and opcode explicit.

The runtime's :class:`~fprimepy.core.model.ComponentModel` is the source: general ports with
their kinds, array sizes, priorities and queue-full policies; the special ports (plus the
``text event`` port FPP requires of every component with events, which fprimepy does not use);
commands with relative opcodes, events with ids, severities, formats and throttles, telemetry
channels with ids and update kinds, and parameters with ids, defaults and set/save opcodes.
"""

from __future__ import annotations

import inspect
from typing import Any

from fprimepy.core.fw import Severity
from fprimepy.core.model import ComponentModel
from fprimepy.errors import InputError
from fprimepy.fpp.names import annotation, ident, string_literal
from fprimepy.fpp.ports import PortCatalog
from fprimepy.fpp.types import fpp_type, literal

__all__ = ("SEVERITIES", "SPECIAL_KINDS", "component_definition", "text_event_port")

SEVERITIES: dict[Severity, str] = {
    Severity.FATAL: "fatal",
    Severity.WARNING_HI: "warning high",
    Severity.WARNING_LO: "warning low",
    Severity.COMMAND: "command",
    Severity.ACTIVITY_HI: "activity high",
    Severity.ACTIVITY_LO: "activity low",
    Severity.DIAGNOSTIC: "diagnostic",
}

# The runtime's special kinds, in the order FPP components usually list them.
SPECIAL_KINDS = (
    "command recv",
    "command reg",
    "command resp",
    "event",
    "text event",
    "time get",
    "telemetry",
    "param get",
    "param set",
)


def text_event_port(model: ComponentModel) -> str:
    """The name of the exported ``text event`` port: ``logTextOut`` unless a port has that name."""
    name = "logTextOut"
    while name in model.inputs or name in model.outputs:
        name = "_" + name
    return name


def _doc(text: str) -> str:
    return inspect.cleandoc(text).split("\n\n")[0]


def _type(annotation_: Any, catalog: PortCatalog, where: str) -> str:
    try:
        return fpp_type(annotation_, catalog.symbols)
    except TypeError as exc:
        raise InputError(f"{where}: {exc}") from None


def _args(args: tuple[tuple[str, Any], ...], catalog: PortCatalog, where: str) -> str:
    if not args:
        return ""
    inner = ", ".join(
        f"{ident(n, f'argument of {where}')}: {_type(a, catalog, f'{where}, argument {n}')}"
        for n, a in args
    )
    return f"({inner})"


def _queue(priority: int, queue_full: str) -> str:
    return f" priority {priority} {queue_full}"


def _size(size: int) -> str:
    return f"[{size}] " if size != 1 else ""


def component_definition(
    cls: type, model: ComponentModel, catalog: PortCatalog, name: str
) -> list[str]:
    """The lines of ``<kind> component <name> { ... }`` for a component class."""
    where = f"component {cls.__module__}.{cls.__qualname__}"
    body: list[str] = []

    general_in = [i for i in model.inputs.values() if not i.special]
    general_out = [o for o in model.outputs.values() if not o.special]
    if general_in or general_out:
        body.append("# ----- general ports")
    for inp in general_in:
        port = ident(inp.name, f"port of {where}")
        line = f"{inp.kind} input port {port}: {_size(inp.size)}{catalog.ref(inp.port_type)}"
        if inp.kind == "async":
            line += _queue(inp.priority, inp.queue_full)
        body.append(line)
    for out in general_out:
        port = ident(out.name, f"port of {where}")
        body.append(f"output port {port}: {_size(out.size)}{catalog.ref(out.port_type)}")

    body += [*([""] if body else []), "# ----- special ports"]
    for kind in SPECIAL_KINDS:
        port_name = text_event_port(model) if kind == "text event" else model.special(kind)
        if kind == "text event" and model.special("event") is None:
            port_name = None
        if port_name is not None:
            body.append(f"{kind} port {ident(port_name, f'port of {where}')}")

    commands = [c for c in model.commands.values() if not c.implicit]
    if commands:
        body += ["", "# ----- commands"]
    for c in commands:
        body += annotation(_doc(c.description))
        mnemonic = ident(c.mnemonic, f"command of {where}")
        line = f"{c.kind} command {mnemonic}{_args(c.arguments, catalog, f'command {c.mnemonic}')}"
        line += f" opcode {c.opcode or 0:#x}"
        if c.kind == "async":
            line += _queue(c.priority, c.queue_full)
        body.append(line)

    if model.events:
        body += ["", "# ----- events"]
    for e in model.events.values():
        body += annotation(_doc(e.description))
        line = (
            f"event {ident(e.name, f'event of {where}')}{_args(e.arguments, catalog, f'event {e.name}')}"
            f" severity {SEVERITIES[e.severity]} id {e.id or 0:#x} format {string_literal(e.format)}"
        )
        if e.throttle is not None:
            line += f" throttle {e.throttle}"
            if e.every is not None:
                seconds, useconds = divmod(round(e.every * 1_000_000), 1_000_000)
                line += f" every {{ seconds = {seconds}, useconds = {useconds} }}"
        body.append(line)

    if model.channels:
        body += ["", "# ----- telemetry"]
    for t in model.channels.values():
        body += annotation(_doc(t.description))
        update = "on change" if t.update == "on_change" else "always"
        line = (
            f"telemetry {ident(t.name, f'channel of {where}')}: "
            f"{_type(t.type, catalog, f'channel {t.name}')} id {t.id or 0:#x} update {update}"
        )
        if t.format:
            line += f" format {string_literal(t.format)}"
        body.append(line)

    if model.params:
        body += ["", "# ----- parameters"]
    for p in model.params.values():
        body += annotation(_doc(p.description))
        type_ = _type(p.type, catalog, f"parameter {p.name}")
        line = f"param {ident(p.name, f'parameter of {where}')}: {type_}"
        default = literal(p.type, p.default, catalog.symbols)
        if default is not None:
            line += f" default {default}"
        set_op = model.commands[f"{p.name}_PRM_SET"].opcode or 0
        save_op = model.commands[f"{p.name}_PRM_SAVE"].opcode or 0
        line += f" id {p.id or 0:#x} set opcode {set_op:#x} save opcode {save_op:#x}"
        body.append(line)

    head = [*annotation(_doc(str(vars(cls).get("__doc__") or "")))]
    head.append(f"{model.kind} component {ident(name, 'component')} {{")
    return [*head, *(f"  {line}" if line else "" for line in body), "}"]
