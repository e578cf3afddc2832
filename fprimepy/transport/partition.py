"""Which node runs which instance, and the connections that cross from one node to another.

An instance runs on the node its ``node:`` key names; instances without one run on the default node
(``ground``). A connection whose two ends are on different nodes is carried by the transport.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.topology.build import Connection, Topology

__all__ = ("DEFAULT_NODE", "NodePlan", "output_name", "placement", "plan_node")

DEFAULT_NODE = "ground"


def output_name(c: Connection) -> str:
    """``instance.port[index]``: the output end that names a connection (each output has one)."""
    return f"{c.source}.{c.source_port}[{c.source_index}]"


def placement(topology: Topology, *, default: str = DEFAULT_NODE) -> dict[str, str]:
    """Every instance's node, in declaration order."""
    return {name: ispec.node or default for name, ispec in topology.spec.instances.items()}


@dataclass(frozen=True)
class NodePlan:
    """One node's share of a topology."""

    node: str
    nodes: tuple[str, ...]
    """Every node of the topology, in order of first appearance."""
    placement: dict[str, str]
    instances: tuple[str, ...]
    """The instances this node runs."""
    outgoing: tuple[Connection, ...]
    """Connections from a local output to another node's input."""
    incoming: tuple[Connection, ...]
    """Connections from another node's output to a local input."""

    @property
    def peers(self) -> tuple[str, ...]:
        """The other nodes this node exchanges messages with."""
        seen = [self.placement[c.target] for c in self.outgoing]
        seen += [self.placement[c.source] for c in self.incoming]
        return tuple(n for n in self.nodes if n in seen and n != self.node)

    def node_of(self, instance: str) -> str:
        return self.placement[instance]

    def __rich_repr__(self) -> Any:
        yield self.node
        yield "instances", len(self.instances)
        yield "peers", self.peers
        yield "outgoing", len(self.outgoing)
        yield "incoming", len(self.incoming)


def plan_node(topology: Topology, node: str, *, default: str = DEFAULT_NODE) -> NodePlan:
    """The share of ``topology`` that ``node`` runs.

    Raises:
        InputError: if no instance is on ``node`` (with the closest node name).
    """
    where = placement(topology, default=default)
    nodes = tuple(dict.fromkeys(where.values()))
    if node not in nodes:
        close = difflib.get_close_matches(node, nodes, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(
            f"--node {node}: no instance of {topology.name} is on node {node!r} "
            f"(nodes: {', '.join(nodes)}){hint}",
            Location(topology.source),
        )
    local = tuple(n for n, at in where.items() if at == node)
    outgoing = tuple(
        c for c in topology.connections if where[c.source] == node and where[c.target] != node
    )
    incoming = tuple(
        c for c in topology.connections if where[c.target] == node and where[c.source] != node
    )
    return NodePlan(node, nodes, where, local, outgoing, incoming)
