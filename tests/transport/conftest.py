"""Fixtures of the transport tests: free loopback ports, a two-node topology, nodes in-process."""

from __future__ import annotations

import asyncio
import socket
import time
from collections.abc import AsyncIterator, Callable, Mapping
from contextlib import asynccontextmanager
from pathlib import Path

import pytest

from fprimepy.pipeline import StrategyKind
from fprimepy.topology import Deployment, load_topology
from fprimepy.topology.build import Topology
from fprimepy.transport import NodeConfig, NodeLink, plan_node
from fprimepy.transport.config import Mode, OfflinePolicy
from tests.transport.nodes import speed_up

ROOT = Path(__file__).resolve().parents[2]

PAIR = """\
topology: Pair
instances:
  client: {class: tests.transport.parts.Client, node: a}
  helper: {class: tests.transport.parts.Client, node: a, base_id: 0x10}
  server: {class: tests.transport.parts.Server, node: b, base_id: 0x100, queue_size: 4}
connections:
  - client.addOut -> server.addIn
  - client.countOut[0] -> server.countIn
  - client.countOut[1] -> server.strictIn
  - server.echoOut -> helper.echoIn
"""


def _split_team(folder: Path, strategy: StrategyKind) -> Path:
    from fprimepy.codegen.team import generate_team
    from fprimepy.transport import assign_nodes

    generate_team(
        ROOT / "specs" / "rescap-rescar" / "team.yaml", folder, autostart=0.5, strategy=strategy
    )
    split = folder / "split.yaml"
    assign_nodes(folder / "topology.yaml", split)
    speed_up(split)
    return split


@pytest.fixture(scope="session")
def team(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The ResCap + ResCar team, split over the nodes ground, rescap and rescar."""
    return _split_team(tmp_path_factory.mktemp("team"), "auto")


@pytest.fixture(scope="session")
def symbolic_team(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """:func:`team` with both robots on symbolic (BDD) strategies."""
    return _split_team(tmp_path_factory.mktemp("symbolic-team"), "symbolic")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture
def pair(tmp_path: Path) -> Topology:
    path = tmp_path / "pair.yaml"
    path.write_text(PAIR, encoding="utf-8")
    return load_topology(path)


@pytest.fixture
def ports() -> dict[str, str]:
    return {n: f"tcp/127.0.0.1:{free_port()}" for n in ("a", "b")}


@pytest.fixture
def node(pair: Topology, ports: dict[str, str]) -> Callable[..., object]:
    """``async with node("a") as (deployment, link)``: node ``a`` of the pair, running."""

    @asynccontextmanager
    async def run(
        name: str,
        *,
        offline: Mapping[str, OfflinePolicy] | None = None,
        reply_within: float = 1.0,
        mode: Mode = "peer",
    ) -> AsyncIterator[tuple[Deployment, NodeLink]]:
        plan = plan_node(pair, name)
        others = tuple(e for n, e in ports.items() if n != name)
        listen = () if mode == "client" else (ports[name],)
        config = NodeConfig(name, mode, listen, others, timeout=reply_within)
        link = NodeLink(pair, plan, config, offline=offline)
        dep = Deployment(pair, instances=plan.instances, connector=link.attach)
        async with link, dep.running():
            yield dep, link

    return run


async def until(condition: Callable[[], bool], within: float = 5.0) -> None:
    """Poll ``condition`` (real time: other nodes run on their own) for at most ``within`` s."""
    deadline = time.monotonic() + within
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"condition not met within {within} s")
        await asyncio.sleep(0.01)


def event_texts(dep: Deployment, name: str) -> list[str]:
    return [r.text for r in dep.unlogged if r.name == name]
