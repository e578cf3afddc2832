"""Node endpoints and the explicit Zenoh configuration (never Zenoh's default)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.transport import NodeConfig, read_nodes_file, zenoh_config
from fprimepy.transport.config import nodes_file_path, parse_endpoint, with_command_line


def test_the_zenoh_config_is_explicit_and_scouts_by_multicast_only_when_asked() -> None:
    conf = zenoh_config(
        NodeConfig("rescap", listen=("tcp/127.0.0.1:7448",), connect=("tcp/127.0.0.1:7447",))
    )
    assert json.loads(conf.get_json("mode")) == "peer"
    assert json.loads(conf.get_json("listen/endpoints")) == ["tcp/127.0.0.1:7448"]
    assert json.loads(conf.get_json("connect/endpoints")) == ["tcp/127.0.0.1:7447"]
    assert json.loads(conf.get_json("scouting/multicast/enabled")) is False
    assert json.loads(conf.get_json("scouting/gossip/enabled")) is False
    asked = zenoh_config(NodeConfig("x", mode="client", multicast=True))
    assert json.loads(asked.get_json("scouting/multicast/enabled")) is True
    assert json.loads(asked.get_json("mode")) == "client"


def test_host_port_means_tcp_and_garbage_is_refused() -> None:
    assert parse_endpoint("127.0.0.1:7447") == "tcp/127.0.0.1:7447"
    assert parse_endpoint("udp/127.0.0.1:7447") == "udp/127.0.0.1:7447"
    with pytest.raises(InputError, match="--zenoh-listen: 'nowhere' is not an endpoint"):
        parse_endpoint("nowhere", option="--zenoh-listen")


def test_connect_entries_naming_nodes_resolve_to_their_listen_endpoints(tmp_path: Path) -> None:
    path = nodes_file_path(tmp_path / "split.yaml")
    assert path.name == "split.nodes.yaml"
    path.write_text(
        "nodes:\n"
        "  ground: {listen: [tcp/127.0.0.1:7447]}\n"
        "  rescap: {listen: ['127.0.0.1:7448'], connect: [ground, tcp/127.0.0.1:9000]}\n"
        "offline:\n  resCapExecutor.signalOut[0]: drop\n",
        encoding="utf-8",
    )
    nodes = read_nodes_file(path)
    rescap = nodes.node("rescap")
    assert rescap.listen == ("tcp/127.0.0.1:7448",)
    assert rescap.connect == ("tcp/127.0.0.1:7447", "tcp/127.0.0.1:9000")
    assert nodes.offline == {"resCapExecutor.signalOut[0]": "drop"}
    assert nodes.node("elsewhere") == NodeConfig("elsewhere")


def test_command_line_lists_replace_the_files(tmp_path: Path) -> None:
    base = NodeConfig("a", listen=("tcp/127.0.0.1:1",), connect=("tcp/127.0.0.1:2",))
    changed = with_command_line(base, mode="router", listen=["127.0.0.1:5"], timeout=0.5)
    assert (changed.mode, changed.listen, changed.connect, changed.timeout) == (
        "router",
        ("tcp/127.0.0.1:5",),
        ("tcp/127.0.0.1:2",),
        0.5,
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("nodes:\n  a: {mode: broker}\n", "nodes.a.mode: 'broker' is not peer, client or router"),
        ("nodes:\n  a: {listne: []}\n", "nodes.a: unknown key 'listne'"),
        ("offline:\n  a.b[0]: keep\n", "offline.a.b[0]: 'keep' is not 'buffer' or 'drop'"),
        ("- just a list\n", "a nodes file is a mapping"),
    ],
)
def test_a_bad_nodes_file_names_the_problem(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "t.nodes.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        read_nodes_file(path)
