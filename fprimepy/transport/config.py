"""Where a node listens and whom it connects to, and the Zenoh configuration that says so.

Never Zenoh's default configuration: it scouts by multicast and listens on every interface. A node's
configuration is explicit: a mode (``peer``, ``client`` or ``router``), ``listen`` and ``connect``
endpoints (``tcp/127.0.0.1:7447``), multicast scouting off unless asked for, gossip off.

The endpoints of every node can be kept next to the topology in ``<topology>.nodes.yaml``
(:func:`assign_nodes <fprimepy.transport.assign.assign_nodes>` writes it)::

    nodes:
      ground: {listen: [tcp/127.0.0.1:7447]}
      rescap: {listen: [tcp/127.0.0.1:7448], connect: [ground]}
      rescar: {listen: [tcp/127.0.0.1:7449], connect: [ground, rescap]}
    offline:                       # per connection: what async messages do while the peer is away
      resCapExecutor.signalOut[0]: drop      # default: buffer (delivered after reconnection)

A ``connect`` entry is an endpoint or the name of another node (meaning that node's listen endpoints).
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from fprimepy.errors import InputError, Location
from fprimepy.reading import YamlLoader, read_text, yaml_error

__all__ = (
    "Mode",
    "NodeConfig",
    "NodesFile",
    "OfflinePolicy",
    "nodes_file_path",
    "parse_endpoint",
    "read_nodes_file",
    "zenoh_config",
)

Mode = Literal["peer", "client", "router"]
OfflinePolicy = Literal["buffer", "drop"]

_ENDPOINT = re.compile(r"^(tcp|udp|tls|quic|ws|unixsock-stream)/(.+)$")


def parse_endpoint(text: str, *, option: str = "endpoint") -> str:
    """A Zenoh endpoint (``tcp/127.0.0.1:7447``); ``HOST:PORT`` alone means ``tcp/HOST:PORT``.

    Raises:
        InputError: if it is neither.
    """
    text = text.strip()
    if _ENDPOINT.match(text):
        return text
    host, sep, port = text.rpartition(":")
    if sep and host and port.isdigit() and int(port) < 65536:
        return f"tcp/{host}:{port}"
    raise InputError(
        f"{option}: {text!r} is not an endpoint (write tcp/127.0.0.1:7447 or 127.0.0.1:7447)"
    )


@dataclass(frozen=True)
class NodeConfig:
    """One node's Zenoh session settings."""

    name: str
    mode: Mode = "peer"
    listen: tuple[str, ...] = ()
    connect: tuple[str, ...] = ()
    multicast: bool = False
    gossip: bool = False
    timeout: float = 2.0
    """Seconds a sync or guarded call to another node waits for its reply."""
    wait: float = 10.0
    """Seconds to wait at start for the nodes this one exchanges with (then start anyway)."""


@dataclass(frozen=True)
class NodesFile:
    """The contents of a ``<topology>.nodes.yaml``."""

    nodes: dict[str, NodeConfig] = field(default_factory=dict)
    offline: dict[str, OfflinePolicy] = field(default_factory=dict)

    def node(self, name: str) -> NodeConfig:
        """The node's settings with ``connect`` entries that name nodes resolved to endpoints."""
        config = self.nodes.get(name, NodeConfig(name))
        connect: list[str] = []
        for entry in config.connect:
            other = self.nodes.get(entry)
            connect.extend(other.listen if other is not None else (entry,))
        return replace(config, connect=tuple(connect))


def nodes_file_path(topology_path: Path | str) -> Path:
    """``folder/topology.nodes.yaml`` for ``folder/topology.yaml``."""
    p = Path(topology_path)
    return p.with_name(p.stem + ".nodes.yaml")


def _strings(value: Any, where: str, source: str) -> tuple[str, ...]:
    if isinstance(value, str):
        return (value,)
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return tuple(value)
    raise InputError(f"{where}: expected a list of endpoints", Location(source))


def read_nodes_file(path: Path | str) -> NodesFile:
    """Read a nodes file (an absent file reads as empty).

    Raises:
        InputError: for a malformed file, naming it.
    """
    import yaml

    p = Path(path)
    if not p.exists():
        return NodesFile()
    source = str(p)
    try:
        text = read_text(p, what="nodes file")
        raw = yaml.load(text, Loader=YamlLoader) or {}
    except yaml.YAMLError as exc:
        raise yaml_error(exc, source, text) from None
    if not isinstance(raw, dict):
        raise InputError("a nodes file is a mapping with 'nodes'", Location(source, 1, 1))
    nodes: dict[str, NodeConfig] = {}
    for name, entry in (raw.get("nodes") or {}).items():
        entry = entry or {}
        if not isinstance(entry, dict):
            raise InputError(f"nodes.{name}: expected a mapping", Location(source))
        unknown = set(entry) - {"mode", "listen", "connect"}
        if unknown:
            raise InputError(f"nodes.{name}: unknown key {sorted(unknown)[0]!r}", Location(source))
        mode = entry.get("mode", "peer")
        if mode not in ("peer", "client", "router"):
            raise InputError(
                f"nodes.{name}.mode: {mode!r} is not peer, client or router", Location(source)
            )
        listen = tuple(
            parse_endpoint(e, option=f"nodes.{name}.listen")
            for e in _strings(entry.get("listen", []), f"nodes.{name}.listen", source)
        )
        connect = _strings(entry.get("connect", []), f"nodes.{name}.connect", source)
        nodes[str(name)] = NodeConfig(str(name), mode, listen, connect)
    offline: dict[str, OfflinePolicy] = {}
    for conn, policy in (raw.get("offline") or {}).items():
        if policy not in ("buffer", "drop"):
            raise InputError(
                f"offline.{conn}: {policy!r} is not 'buffer' or 'drop'", Location(source)
            )
        offline[str(conn)] = policy
    return NodesFile(nodes, offline)


def zenoh_config(node: NodeConfig) -> Any:
    """The explicit :class:`zenoh.Config` of ``node`` (never Zenoh's default)."""
    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("mode", json.dumps(node.mode))
    conf.insert_json5("listen/endpoints", json.dumps(list(node.listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(node.connect)))
    conf.insert_json5("scouting/multicast/enabled", json.dumps(node.multicast))
    conf.insert_json5("scouting/gossip/enabled", json.dumps(node.gossip))
    return conf


def with_command_line(
    node: NodeConfig,
    *,
    mode: str | None = None,
    listen: Sequence[str] = (),
    connect: Sequence[str] = (),
    multicast: bool = False,
    timeout: float | None = None,
    wait: float | None = None,
) -> NodeConfig:
    """``node`` with what the command line says instead (lists given replace the file's)."""
    changes: dict[str, Any] = {}
    if mode is not None:
        changes["mode"] = mode
    if listen:
        changes["listen"] = tuple(parse_endpoint(e, option="--zenoh-listen") for e in listen)
    if connect:
        changes["connect"] = tuple(parse_endpoint(e, option="--zenoh-connect") for e in connect)
    if multicast:
        changes["multicast"] = True
    if timeout is not None:
        changes["timeout"] = timeout
    if wait is not None:
        changes["wait"] = wait
    return replace(node, **changes)
