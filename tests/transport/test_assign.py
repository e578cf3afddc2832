"""Splitting a generated team over nodes, and one node's share of a topology."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from fprimepy.errors import InputError
from fprimepy.topology import load_topology
from fprimepy.topology.build import Topology
from fprimepy.transport import assign_nodes, plan_node
from fprimepy.transport.config import nodes_file_path, read_nodes_file


def test_each_robot_gets_its_own_node_and_the_rest_stays_on_ground(team: Path) -> None:
    split = yaml.safe_load(team.read_text(encoding="utf-8"))["instances"]
    nodes = {name: entry["node"] for name, entry in split.items()}
    assert {n for n, at in nodes.items() if at == "rescap"} == {
        "resCapController",
        "resCapExecutor",
        "resCapStart",
        "resCapMove",
        "resCap_attack",
        "resCap_attack_over",
        "resCap_take_photo",
    }
    assert {n for n, at in nodes.items() if at == "rescar"} == {
        "resCarController",
        "resCarExecutor",
        "resCarStart",
        "resCarMove",
        "resCar_any_region",
    }
    assert {n for n, at in nodes.items() if at == "ground"} == {
        "cmdDisp",
        "eventLogger",
        "tlmStore",
        "prmDb",
        "timeSource",
        "rateDriver",
        "rateGroup1",
        "simManager",
        "envManager",
    }


def test_the_nodes_file_gives_every_node_an_endpoint_and_a_mesh(team: Path) -> None:
    nodes = read_nodes_file(nodes_file_path(team))
    assert nodes.node("ground").listen == ("tcp/127.0.0.1:7447",)
    assert nodes.node("rescar").connect == ("tcp/127.0.0.1:7447", "tcp/127.0.0.1:7448")


def test_the_split_topology_still_loads_and_each_node_sees_its_cross_connections(
    team: Path,
) -> None:
    topology = load_topology(team)
    rescap = plan_node(topology, "rescap")
    assert set(rescap.peers) == {"ground", "rescar"}
    signals = [str(c) for c in rescap.outgoing if c.source_port == "signalOut"]
    assert signals == ["resCapExecutor.signalOut[0] -> resCarExecutor.signalIn[0]"]
    assert all(topology.spec.instances[c.source].node == "rescap" for c in rescap.outgoing)


def test_an_explicit_assignment_wins_and_an_unknown_instance_writes_nothing(
    team: Path, tmp_path: Path
) -> None:
    where = assign_nodes(team, tmp_path / "a.yaml", nodes={"envManager": "rescap"}, base_port=None)
    assert where["envManager"] == "rescap"
    assert not nodes_file_path(tmp_path / "a.yaml").exists()
    with pytest.raises(InputError, match="unknown instance 'envManagr'; did you mean 'envManager'"):
        assign_nodes(team, tmp_path / "b.yaml", nodes={"envManagr": "x"})
    assert not (tmp_path / "b.yaml").exists()


def test_an_unknown_node_suggests_the_closest(pair: Topology) -> None:
    with pytest.raises(InputError, match="no instance of Pair is on node 'c'"):
        plan_node(pair, "c")
    with pytest.raises(InputError, match="did you mean 'b'"):
        plan_node(pair, "bb")


def test_a_node_plan_renders_its_share(team: Path) -> None:
    import io

    from rich.console import Console

    console = Console(file=io.StringIO(), width=100, color_system=None)
    console.print(plan_node(load_topology(team), "rescar"))
    text = console.file.getvalue()  # type: ignore[attr-defined]
    assert (
        text
        == "NodePlan('rescar', instances=5, peers=('ground', 'rescap'), outgoing=18, incoming=5)\n"
    )


def test_nodes_already_in_the_file_are_kept(team: Path, tmp_path: Path) -> None:
    data = yaml.safe_load(team.read_text(encoding="utf-8"))
    data["instances"]["envManager"]["node"] = "field"
    edited = team.parent / "edited.yaml"
    edited.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    where = assign_nodes(edited, tmp_path / "again.yaml", base_port=None)
    assert where["envManager"] == "field"
    assert where["resCapExecutor"] == "rescap"
