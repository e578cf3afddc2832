"""From a topology file to a checked :class:`Topology`: classes resolved, patterns expanded, graph checked.

Checks (each error names the file and line): unknown class, duplicate instance names, overlapping id
ranges, unknown ports or indices, port type mismatch, an output index connected twice, required
special ports left unconnected, and a cycle of synchronous calls between instances.
"""

from __future__ import annotations

import difflib
import importlib
import itertools
import re
import sys
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx

from fprimepy.core.component import Component
from fprimepy.core.fw import Cmd, CmdReg, CmdResponsePort, Log, PrmGet, PrmSet, TimeGet, Tlm
from fprimepy.core.model import DROPPED_CHANNEL, FAULT_EVENT, ComponentModel
from fprimepy.errors import InputError, Location
from fprimepy.topology.schema import ConnectionSpec, TopologySpec, load_topology_spec
from fprimepy.topology.yamlsource import location_of

__all__ = ("Connection", "Topology", "load_topology")

#: the largest id (of a command opcode, an event, a channel, a parameter): F Prime's ids are U32
MAX_ID = 0xFFFF_FFFF
#: a component class as a topology names it: ``package.module.Class``
_DOTTED = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)+")


@dataclass(frozen=True)
class Connection:
    """One port connection; ``origin`` is ``"direct"`` or the pattern kind that made it."""

    source: str
    source_port: str
    source_index: int
    target: str
    target_port: str
    target_index: int
    origin: str = "direct"
    line: int | None = None

    def __str__(self) -> str:
        return (
            f"{self.source}.{self.source_port}[{self.source_index}] -> "
            f"{self.target}.{self.target_port}[{self.target_index}]"
        )


@dataclass
class Topology:
    """A checked topology, ready to instantiate as a :class:`~fprimepy.topology.deployment.Deployment`."""

    spec: TopologySpec
    classes: dict[str, type[Component]]
    connections: list[Connection]
    graph: nx.MultiDiGraph = field(repr=False)
    #: the file's data as read (line numbers for errors), when it came from a file
    raw: Any = field(default=None, repr=False, compare=False)

    @property
    def name(self) -> str:
        return self.spec.topology

    @property
    def source(self) -> str:
        return self.spec.source

    def model(self, instance: str) -> ComponentModel:
        return self.classes[instance].__fprimepy_model__

    def _where(self, instance: str) -> Location:
        """Where the file declares ``instance`` (its ``init``, if it has one)."""
        path: tuple[str, ...] = ("instances", instance, "init")
        return (
            location_of(self.source, self.raw, path)
            if self.raw is not None
            else Location(self.source)
        )

    def instantiate(
        self, overrides: dict[str, dict[str, Any]] | None = None
    ) -> dict[str, Component]:
        """Create every instance (unconnected), in declaration order."""
        instances: dict[str, Component] = {}
        for name, ispec in self.spec.instances.items():
            init = {**ispec.init, **(overrides or {}).get(name, {})}
            try:
                instances[name] = self.classes[name](
                    name,
                    base_id=ispec.base_id,
                    queue_size=ispec.queue_size,
                    priority=ispec.priority,
                    **init,
                )
            except TypeError as exc:
                raise InputError(
                    f"instance {name}: bad init arguments: {exc}", self._where(name)
                ) from None
            except ValueError as exc:
                raise InputError(f"instance {name}: {exc}", self._where(name)) from None
        return instances

    def __rich_console__(self, console: Any, options: Any) -> Any:
        from rich.table import Table

        table = Table(title=f"topology {self.name} ({self.source})", title_justify="left")
        for col in (
            "instance",
            "class",
            "kind",
            "base id",
            "queue",
            "ports in/out",
            "cmds",
            "events",
            "tlm",
            "prm",
        ):
            table.add_column(col)
        for name, ispec in self.spec.instances.items():
            m = self.model(name)
            user_events = [e for e in m.events if e != FAULT_EVENT]
            user_channels = [c for c in m.channels if c != DROPPED_CHANNEL]
            table.add_row(
                name,
                ispec.class_,
                m.kind,
                hex(ispec.base_id),
                str(ispec.queue_size) if m.kind != "passive" else "-",
                f"{len(m.inputs)}/{len(m.outputs)}",
                str(len(m.commands)),
                str(len(user_events)),
                str(len(user_channels)),
                str(len(m.params)),
            )
        yield table
        by_origin: dict[str, int] = {}
        for c in self.connections:
            by_origin[c.origin] = by_origin.get(c.origin, 0) + 1
        parts = ", ".join(f"{n} {o}" for o, n in sorted(by_origin.items()))
        yield f"{len(self.spec.instances)} instances, {len(self.connections)} connections ({parts})"


def load_topology(path: Path | str) -> Topology:
    """Load, resolve and check a topology file.

    Raises:
        InputError: with the file and line of the first problem found.
    """
    spec, direct, raw = load_topology_spec(path)
    source = spec.source
    folder = str(Path(source).resolve().parent)
    while folder in sys.path:  # this topology's folder first: its packages win over others'
        sys.path.remove(folder)
    sys.path.insert(0, folder)
    _forget_modules_of_other_folders(
        Path(folder), {i.class_.split(".")[0] for i in spec.instances.values()}
    )
    classes = {
        name: _resolve(name, ispec.class_, source, raw) for name, ispec in spec.instances.items()
    }
    models = {name: cls.__fprimepy_model__ for name, cls in classes.items()}
    _check_id_ranges(spec, models, raw)
    connections = [_check_direct(c, models, source) for c in direct]
    _check_outputs_once(connections, source)
    connections += _expand_patterns(spec, models, connections, raw)
    _check_outputs_once(connections, source)
    _check_special_ports(spec, models, connections, raw)
    graph = _graph(spec, models, connections)
    _check_sync_cycles(graph, models, source)
    return Topology(spec, classes, connections, graph, raw)


def _forget_modules_of_other_folders(folder: Path, packages: set[str]) -> None:
    """Two deployments may both have a ``global_control`` or a ``rescap`` package: when the topology's
    folder holds one, drop a same-named module imported from elsewhere, so this folder's is used."""
    for package in packages:
        here = folder / package
        if not (here.with_suffix(".py").exists() or (here / "__init__.py").exists()):
            continue
        loaded = sys.modules.get(package)
        origin = getattr(loaded, "__file__", None)
        if loaded is None or (origin is not None and Path(origin).resolve().is_relative_to(folder)):
            continue
        for name in [m for m in sys.modules if m == package or m.startswith(package + ".")]:
            del sys.modules[name]


def _suggest(name: str, known: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def _resolve(instance: str, dotted: str, source: str, raw: Any) -> type[Component]:
    where = location_of(source, raw, ("instances", instance, "class"))
    module_name, _, attr = dotted.rpartition(".")
    if not module_name or not _DOTTED.fullmatch(dotted):
        raise InputError(
            f"instance {instance}: class {dotted!r} must be a dotted path of names (module.Class)",
            where,
        )
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        top = Path(module_name.split(".")[0])
        hint = (
            "; it is in the current directory, which is searched only with -I ."
            if top.with_suffix(".py").is_file() or (top / "__init__.py").is_file()
            else ""
        )
        raise InputError(
            f"instance {instance}: unknown class {dotted!r} (cannot import {module_name}: "
            f"{exc}){hint}",
            where,
        ) from None
    cls = getattr(module, attr, None)
    if cls is None:
        names = [
            n for n, v in vars(module).items() if isinstance(v, type) and issubclass(v, Component)
        ]
        raise InputError(
            f"instance {instance}: unknown class {dotted!r}{_suggest(attr, names)}", where
        )
    if not (isinstance(cls, type) and issubclass(cls, Component)) or vars(cls).get(
        "__fprimepy_abstract__"
    ):
        raise InputError(f"instance {instance}: {dotted} is not a concrete component class", where)
    return cls


def _check_id_ranges(spec: TopologySpec, models: dict[str, ComponentModel], raw: Any) -> None:
    spans = sorted(
        (ispec.base_id, ispec.base_id + models[name].id_span, name)
        for name, ispec in spec.instances.items()
    )
    for lo, hi, name in spans:
        if hi - 1 > MAX_ID:
            raise InputError(
                f"instance {name}: ids {lo:#x}..{hi - 1:#x} do not fit in F Prime's U32 ids "
                f"(at most {MAX_ID:#x})",
                location_of(spec.source, raw, ("instances", name, "base_id")),
            )
    for (lo1, hi1, a), (lo2, hi2, b) in itertools.pairwise(spans):
        if lo2 < hi1:
            raise InputError(
                f"instance {b}: ids {lo2:#x}..{hi2 - 1:#x} overlap those of {a} ({lo1:#x}..{hi1 - 1:#x})",
                location_of(spec.source, raw, ("instances", b, "base_id")),
            )


def _check_direct(c: ConnectionSpec, models: dict[str, ComponentModel], source: str) -> Connection:
    where = Location(source, c.line)
    for inst in (c.source, c.target):
        if inst not in models:
            raise InputError(
                f"connection {c}: unknown instance {inst!r}{_suggest(inst, models)}", where
            )
    out_model, in_model = models[c.source], models[c.target]
    out = out_model.outputs.get(c.source_port)
    if out is None:
        raise InputError(
            f"connection {c}: {c.source} has no output port {c.source_port!r}{_suggest(c.source_port, out_model.outputs)}",
            where,
        )
    inp = in_model.inputs.get(c.target_port)
    if inp is None:
        raise InputError(
            f"connection {c}: {c.target} has no input port {c.target_port!r}{_suggest(c.target_port, in_model.inputs)}",
            where,
        )
    if c.source_index >= out.size:
        raise InputError(
            f"connection {c}: {c.source}.{c.source_port} has {out.size} port(s)", where
        )
    if c.target_index >= inp.size:
        raise InputError(
            f"connection {c}: {c.target}.{c.target_port} has {inp.size} port(s)", where
        )
    if out.port_type is not inp.port_type:
        a, b = out.port_type.__qualname__, inp.port_type.__qualname__
        if a == b:  # two port types of one name: say where each is defined
            a, b = (f"{t.__module__}.{t.__qualname__}" for t in (out.port_type, inp.port_type))
        raise InputError(
            f"connection {c}: port type mismatch: {c.source}.{c.source_port} is {a}, "
            f"{c.target}.{c.target_port} is {b}",
            where,
        )
    return Connection(
        c.source,
        c.source_port,
        c.source_index,
        c.target,
        c.target_port,
        c.target_index,
        "direct",
        c.line,
    )


def _check_outputs_once(connections: list[Connection], source: str) -> None:
    seen: dict[tuple[str, str, int], Connection] = {}
    for c in connections:
        key = (c.source, c.source_port, c.source_index)
        if key in seen:
            first = seen[key]
            raise InputError(
                f"output {c.source}.{c.source_port}[{c.source_index}] is connected twice "
                f"(to {first.target}.{first.target_port} and {c.target}.{c.target_port})",
                Location(source, c.line if c.line is not None else first.line),
            )
        seen[key] = c


def _port_of_type(model: ComponentModel, port_type: type, direction: str) -> str | None:
    ports = model.inputs if direction == "in" else model.outputs
    for name, spec in ports.items():
        if spec.port_type is port_type and spec.special == "":
            return name
    return None


# pattern kind -> [(special output kind on each instance, the target's port type, direction of that port)]
_PATTERNS: dict[str, list[tuple[str, type, str]]] = {
    "command": [
        ("command reg", CmdReg, "in"),
        ("command recv", Cmd, "out"),
        ("command resp", CmdResponsePort, "in"),
    ],
    "event": [("event", Log, "in")],
    "telemetry": [("telemetry", Tlm, "in")],
    "param": [("param get", PrmGet, "in"), ("param set", PrmSet, "in")],
    "time": [("time get", TimeGet, "in")],
}


def _expand_patterns(
    spec: TopologySpec, models: dict[str, ComponentModel], direct: list[Connection], raw: Any
) -> list[Connection]:
    result: list[Connection] = []
    used_out = {(c.source, c.source_port) for c in direct}
    used_in = {(c.target, c.target_port) for c in direct}
    taken: dict[tuple[str, str], set[int]] = {}
    for c in direct:
        taken.setdefault((c.target, c.target_port), set()).add(c.target_index)
        taken.setdefault((c.source, c.source_port), set()).add(c.source_index)
    for kind, roles in _PATTERNS.items():
        target = getattr(spec.patterns, kind)
        if target is None:
            continue
        where = location_of(spec.source, raw, ("patterns", kind))
        if target not in models:
            raise InputError(
                f"{kind} pattern: unknown instance {target!r}{_suggest(target, models)}", where
            )
        tmodel = models[target]
        ports = {}
        for special, ptype, direction in roles:
            port = _port_of_type(tmodel, ptype, direction)
            if port is None:
                raise InputError(
                    f"{kind} pattern: {target} has no {'input' if direction == 'in' else 'output'} port of type {ptype.__name__}",
                    where,
                )
            ports[special] = port
        for name, model in models.items():
            if not all(model.special(s) for s, _, _ in roles):
                continue
            if any(
                (name, model.special(s)) in used_out or (name, model.special(s)) in used_in
                for s, _, _ in roles
            ):
                continue
            if kind == "command":
                slot = _free_slot(
                    taken, tmodel, target, ports["command reg"], ports["command recv"]
                )
                if slot is None:
                    raise InputError(
                        f"command pattern: {target} has no free command slot for {name}", where
                    )
                result.append(
                    Connection(
                        name,
                        model.special("command reg") or "",
                        0,
                        target,
                        ports["command reg"],
                        slot,
                        kind,
                    )
                )
                result.append(
                    Connection(
                        target,
                        ports["command recv"],
                        slot,
                        name,
                        model.special("command recv") or "",
                        0,
                        kind,
                    )
                )
                result.append(
                    Connection(
                        name,
                        model.special("command resp") or "",
                        0,
                        target,
                        ports["command resp"],
                        0,
                        kind,
                    )
                )
            elif kind == "param":
                slot = _free_slot(taken, tmodel, target, ports["param get"], ports["param set"])
                if slot is None:
                    raise InputError(
                        f"param pattern: {target} has no free parameter slot for {name}", where
                    )
                result.append(
                    Connection(
                        name,
                        model.special("param get") or "",
                        0,
                        target,
                        ports["param get"],
                        slot,
                        kind,
                    )
                )
                result.append(
                    Connection(
                        name,
                        model.special("param set") or "",
                        0,
                        target,
                        ports["param set"],
                        slot,
                        kind,
                    )
                )
            else:
                special, _, _ = roles[0]
                result.append(
                    Connection(
                        name, model.special(special) or "", 0, target, ports[special], 0, kind
                    )
                )
    return result


def _free_slot(
    taken: dict[tuple[str, str], set[int]], model: ComponentModel, target: str, a: str, b: str
) -> int | None:
    size = min(_size(model, a), _size(model, b))
    used_a = taken.setdefault((target, a), set())
    used_b = taken.setdefault((target, b), set())
    for i in range(size):
        if i not in used_a and i not in used_b:
            used_a.add(i)
            used_b.add(i)
            return i
    return None


def _size(model: ComponentModel, port: str) -> int:
    spec = model.inputs.get(port) or model.outputs.get(port)
    return spec.size if spec is not None else 0


def _check_special_ports(
    spec: TopologySpec, models: dict[str, ComponentModel], connections: list[Connection], raw: Any
) -> None:
    connected = {(c.source, c.source_port) for c in connections} | {
        (c.target, c.target_port) for c in connections
    }
    for name, model in models.items():
        required: list[tuple[str, str]] = []
        if model.commands:
            required += [
                ("command recv", "commands"),
                ("command reg", "commands"),
                ("command resp", "commands"),
            ]
        if any(e != FAULT_EVENT for e in model.events):
            required.append(("event", "events"))
        if any(c != DROPPED_CHANNEL for c in model.channels):
            required.append(("telemetry", "telemetry"))
        if model.params:
            required += [("param get", "parameters")]
        for special, why in required:
            port = model.special(special)
            if port is not None and (name, port) not in connected:
                raise InputError(
                    f"instance {name} has {why} but its {special} port {port!r} is not connected "
                    f"(add a '{_pattern_for(special)}' pattern or a connection)",
                    location_of(spec.source, raw, ("instances", name)),
                )


def _pattern_for(special: str) -> str:
    for kind, roles in _PATTERNS.items():
        if any(s == special for s, _, _ in roles):
            return f"patterns: {kind}"
    return special


def _graph(
    spec: TopologySpec, models: dict[str, ComponentModel], connections: list[Connection]
) -> nx.MultiDiGraph:
    g = nx.MultiDiGraph()
    for name, ispec in spec.instances.items():
        g.add_node(name, cls=ispec.class_, kind=models[name].kind)
    for c in connections:
        kind = models[c.target].inputs[c.target_port].kind
        g.add_edge(c.source, c.target, connection=c, kind=kind)
    return g


def _check_sync_cycles(
    graph: nx.MultiDiGraph, models: dict[str, ComponentModel], source: str
) -> None:
    # Pattern connections into the services (registration, telemetry, parameters, time) end in
    # handlers that make no synchronous calls, so only commands sent by the dispatcher can recurse.
    sync = nx.DiGraph()
    for a, b, data in graph.edges(data=True):
        c: Connection = data["connection"]
        leaf = c.origin != "direct" and c.target_port != models[b].special("command recv")
        if a != b and data["kind"] in ("sync", "guarded") and not leaf:
            sync.add_edge(a, b, connection=c)
    try:
        cycle = nx.find_cycle(sync)
    except nx.NetworkXNoCycle:
        return
    path = " -> ".join([cycle[0][0], *(b for _, b in cycle)])
    first: Connection = sync.edges[cycle[0][0], cycle[0][1]]["connection"]
    raise InputError(
        f"cycle of synchronous calls: {path} (each call would wait on the next forever)",
        Location(source, first.line),
    )
