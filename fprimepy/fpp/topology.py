"""Instances and the topology as FPP: base ids, queue sizes and priorities; every connection.

Connections are written explicitly, with the port indices the runtime uses, in graphs named as
FPP names its pattern graphs (``Command``, ``CommandRegistration``, ``CommandResponse``,
``Events``, ``Telemetry``, ``Parameters``, ``Time``) plus ``Direct`` for the topology file's own
connections. With ``patterns=True`` the pattern connections are written as FPP's pattern
specifiers instead (``command connections instance cmdDisp`` ...), and FPP numbers them itself.
"""

from __future__ import annotations

from fprimepy.core.model import ComponentModel
from fprimepy.fpp.layout import HEADER
from fprimepy.fpp.names import ident, qualified
from fprimepy.topology import Connection, Topology

__all__ = ("GRAPH_ORDER", "graph_of", "instances_fpp", "topology_fpp")

GRAPH_ORDER = (
    "Command",
    "CommandRegistration",
    "CommandResponse",
    "Events",
    "Telemetry",
    "Parameters",
    "Time",
    "Direct",
)

_GRAPHS = {"event": "Events", "telemetry": "Telemetry", "param": "Parameters", "time": "Time"}


def graph_of(connection: Connection, models: dict[str, ComponentModel]) -> str:
    """The FPP connection graph a runtime connection belongs to."""
    if connection.origin == "command":
        source = models[connection.source]
        special = source.special("command reg"), source.special("command resp")
        if connection.source_port == special[0]:
            return "CommandRegistration"
        if connection.source_port == special[1]:
            return "CommandResponse"
        return "Command"
    return _GRAPHS.get(connection.origin, "Direct")


def instances_fpp(topology: Topology, component_names: dict[type, tuple[str, ...]]) -> str:
    """``instances.fpp``: one instance per topology instance, at the top level."""
    lines = [HEADER, ""]
    for name, ispec in topology.spec.instances.items():
        model = topology.model(name)
        cls = topology.classes[name]
        line = (
            f"instance {ident(name, 'instance')}: {qualified(component_names[cls])}"
            f" base id {ispec.base_id:#06x}"
        )
        if model.kind != "passive":
            line += f" queue size {ispec.queue_size}"
        if model.kind == "active":
            line += f" priority {ispec.priority}"
        lines.append(line)
    return "\n".join(lines) + "\n"


def _endpoint(instance: str, port: str, index: int) -> str:
    return f"{ident(instance, 'instance')}.{ident(port, 'port')}[{index}]"


def topology_fpp(topology: Topology, *, patterns: bool = False, deployment: bool = False) -> str:
    """``topology.fpp``: the instances, the pattern graphs and the direct connections."""
    models = {name: topology.model(name) for name in topology.spec.instances}
    keyword = "deployment topology" if deployment else "topology"
    lines = [HEADER, "", f"{keyword} {ident(topology.name, 'topology')} {{", ""]
    lines += [f"  instance {ident(name, 'instance')}" for name in topology.spec.instances]

    graphs: dict[str, list[str]] = {}
    for c in topology.connections:
        if patterns and c.origin != "direct":
            continue
        text = (
            f"{_endpoint(c.source, c.source_port, c.source_index)} -> "
            f"{_endpoint(c.target, c.target_port, c.target_index)}"
        )
        graphs.setdefault(graph_of(c, models), []).append(text)

    if patterns:
        kinds = [
            (kind, getattr(topology.spec.patterns, kind))
            for kind in ("command", "event", "telemetry", "param", "time")
        ]
        specifiers = [
            f"  {kind} connections instance {ident(target, 'instance')}"
            for kind, target in kinds
            if target is not None
        ]
        if specifiers:
            lines += ["", "  # ----- pattern graphs", *specifiers]

    for graph in GRAPH_ORDER:
        if graph in graphs:
            lines += ["", f"  connections {graph} {{"]
            lines += [f"    {text}" for text in graphs[graph]]
            lines.append("  }")
    lines += ["", "}"]
    return "\n".join(lines) + "\n"
