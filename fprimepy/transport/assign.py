"""Split a generated team topology over nodes: each robot on its own node, the rest on ``ground``.

An instance belongs to a robot when its class lives in that robot's generated package (a folder
next to the topology, such as ``rescap/``) or when its ``init`` names the robot's ``mission``
(``StartAction``, ``MoveAction`` and the actions). The services (dispatcher, event logger,
telemetry, parameters, time, rate groups) and the global control (``simManager``, ``envManager``)
stay on the ground node. ::

    assign_nodes("gen/topology.yaml", "gen/topology.nodes-split.yaml")
    # fprimepy run gen/topology.nodes-split.yaml --node ground   (and --node rescap, --node rescar)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.reading import YamlLoader, read_text, yaml_error
from fprimepy.transport.config import nodes_file_path
from fprimepy.transport.partition import DEFAULT_NODE

__all__ = ("assign_nodes", "robot_of")


def robot_of(instance: Mapping[str, Any], robots: set[str]) -> str | None:
    """The robot (lower-case mission name) an instance entry belongs to, or ``None``."""
    dotted = str(instance.get("class", ""))
    package = dotted.split(".", 1)[0]
    if package in robots:
        return package
    init = instance.get("init") or {}
    mission = init.get("mission") if isinstance(init, dict) else None
    if isinstance(mission, str) and mission.lower() in robots:
        return mission.lower()
    return None


def _robots(folder: Path) -> set[str]:
    return {p.name for p in folder.iterdir() if p.is_dir() and (p / "mission.py").is_file()}


def _flow(value: Any) -> str:
    import yaml

    text: str = yaml.safe_dump(value, default_flow_style=True, width=10_000, sort_keys=False)
    return text.strip()


def _dump_topology(data: dict[str, Any]) -> str:
    """One instance per line, one connection per line, like the generator writes them."""
    import yaml

    lines: list[str] = []
    for key, value in data.items():
        if key == "instances":
            lines.append("instances:")
            width = max((len(n) for n in value), default=0) + 1
            lines += [f"  {(n + ':').ljust(width)} {_flow(e)}" for n, e in value.items()]
        elif key == "connections" and isinstance(value, list):
            lines.append("connections:")
            lines += [f"  - {c}" for c in value]
        else:
            lines.append(yaml.safe_dump({key: value}, sort_keys=False).rstrip())
    return "\n".join(lines) + "\n"


def assign_nodes(
    topology_path: Path | str,
    out_path: Path | str,
    *,
    ground: str = DEFAULT_NODE,
    nodes: Mapping[str, str] | None = None,
    host: str = "127.0.0.1",
    base_port: int | None = 7447,
    transform: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, str]:
    """Write a copy of a generated team topology with a ``node:`` on every instance.

    ``transform`` changes the topology's ``instances`` (parsed YAML, in place) before they are
    placed: e.g. :func:`fprimepy.sim.runner.use_simulator` gives the robots the simulator's
    components.

    ``nodes`` assigns instances explicitly (instance -> node) and wins over a ``node:`` already in
    the file, which wins over the rule above. With
    ``base_port``, the nodes file next to ``out_path`` (``<stem>.nodes.yaml``) is written too: the
    ground node listens on ``host:base_port``, the next node on ``base_port + 1`` ..., and each
    node connects to every node before it. Returns the placement (instance -> node).

    Raises:
        InputError: if the topology cannot be read or ``nodes`` names an unknown instance;
            nothing is written then.
    """
    import yaml

    source = Path(topology_path)
    text = read_text(source, what="topology")
    try:
        raw = yaml.load(text, Loader=YamlLoader)
    except yaml.YAMLError as exc:
        raise yaml_error(exc, str(source), text) from None
    if not isinstance(raw, dict) or not isinstance(raw.get("instances"), dict):
        raise InputError(
            "a topology file must be a mapping with 'instances'", Location(str(source), 1, 1)
        )
    instances: dict[str, Any] = raw["instances"]
    if transform is not None:
        transform(instances)
    explicit = dict(nodes or {})
    for name in explicit:
        if name not in instances:
            import difflib

            close = difflib.get_close_matches(name, list(instances), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"nodes: unknown instance {name!r}{hint}", Location(str(source)))
    robots = _robots(source.resolve().parent)
    where: dict[str, str] = {}
    out_instances: dict[str, Any] = {}
    for name, entry in instances.items():
        if not isinstance(entry, dict):
            raise InputError(f"instances.{name}: expected a mapping", Location(str(source)))
        given = entry.get("node")
        node = explicit.get(name) or given or robot_of(entry, robots) or ground
        where[name] = node
        out_instances[name] = {**entry, "node": node}
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = f"# Node-assigned copy of {source.name} (fprimepy.transport.assign_nodes).\n"
    text += _dump_topology({k: (out_instances if k == "instances" else v) for k, v in raw.items()})
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(out)
    if base_port is not None:
        order = list(dict.fromkeys([ground, *where.values()]))
        entries: dict[str, Any] = {}
        for i, node in enumerate(order):
            endpoints: dict[str, Any] = {"listen": [f"tcp/{host}:{base_port + i}"]}
            if i:
                endpoints["connect"] = order[:i]
            entries[node] = endpoints
        side = nodes_file_path(out)
        tmp = side.with_name(side.name + ".tmp")
        tmp.write_text(
            "# Endpoints of each node (fprimepy run --node NAME reads this).\n"
            + yaml.safe_dump({"nodes": entries}, sort_keys=False, default_flow_style=None),
            encoding="utf-8",
        )
        tmp.replace(side)
    return where
