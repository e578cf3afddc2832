"""The dictionary fpp-to-dict makes of the export has the runtime's opcodes and ids."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from fprimepy.fpp import export_topology, fpp_dictionary, write_dictionary
from fprimepy.topology import Deployment, Topology, load_topology

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="module")
def ref_dictionary(ref_topology: Topology) -> dict[str, Any]:
    return fpp_dictionary(export_topology(ref_topology))


@pytest.fixture(scope="module")
def rescap_dictionary(rescap_topology: Topology) -> dict[str, Any]:
    return fpp_dictionary(export_topology(rescap_topology))


def runtime_numbers(topology: Topology, tmp_path: Path) -> dict[str, dict[str, int]]:
    """Every absolute opcode and id as the runtime computes them (base id + relative id)."""
    deployment = Deployment(topology, overrides={"prmDb": {"path": str(tmp_path / "p.dat")}})
    numbers: dict[str, dict[str, int]] = {
        "commands": {name: entry.opcode for name, entry in deployment.commands.items()},
        "events": {},
        "telemetryChannels": {},
        "parameters": {},
    }
    for instance, ispec in topology.spec.instances.items():
        model = topology.model(instance)
        base = ispec.base_id
        numbers["events"].update(
            {f"{instance}.{n}": base + (e.id or 0) for n, e in model.events.items()}
        )
        numbers["telemetryChannels"].update(
            {f"{instance}.{n}": base + (c.id or 0) for n, c in model.channels.items()}
        )
        numbers["parameters"].update(
            {f"{instance}.{n}": base + (p.id or 0) for n, p in model.params.items()}
        )
    return numbers


def dictionary_numbers(data: dict[str, Any]) -> dict[str, dict[str, int]]:
    key = {"commands": "opcode"}
    return {
        section: {entry["name"]: entry[key.get(section, "id")] for entry in data[section]}
        for section in ("commands", "events", "telemetryChannels", "parameters")
    }


@pytest.mark.parametrize("name", ["ref", "rescap"])
def test_dictionary_opcodes_and_ids_equal_the_runtimes(
    name: str,
    request: pytest.FixtureRequest,
    tmp_path: Path,
) -> None:
    topology: Topology = request.getfixturevalue(f"{name}_topology")
    data: dict[str, Any] = request.getfixturevalue(f"{name}_dictionary")
    assert dictionary_numbers(data) == runtime_numbers(topology, tmp_path)


def test_dictionary_entries_carry_kinds_severities_and_defaults(
    ref_dictionary: dict[str, Any],
) -> None:
    commands = {c["name"]: c for c in ref_dictionary["commands"]}
    assert commands["signalGen.SignalGen_Settings"]["commandKind"] == "async"
    assert [p["name"] for p in commands["signalGen.SignalGen_Settings"]["formalParams"]] == [
        "frequency",
        "amplitude",
        "type",
    ]
    assert commands["counter.STEP_PRM_SET"]["commandKind"] == "set"
    assert commands["counter.STEP_PRM_SAVE"]["opcode"] == 0x1201
    events = {e["name"]: e for e in ref_dictionary["events"]}
    assert events["cmdDisp.OpCodeDispatched"]["severity"] == "COMMAND"
    assert events["counter.Milestone"]["throttle"] == {
        "count": 3,
        "every": {"seconds": 10, "useconds": 0},
    }
    channels = {c["name"]: c for c in ref_dictionary["telemetryChannels"]}
    assert channels["recorder.Peak"]["telemetryUpdate"] == "on change"
    params = {p["name"]: p for p in ref_dictionary["parameters"]}
    assert params["signalGen.FREQUENCY"]["default"] == 0.5
    types = {t["qualifiedName"] for t in ref_dictionary["typeDefinitions"]}
    assert {
        "fprimepy.components.demo.SignalType",
        "ComCfg.Apid",
        "TimeBase",
        "FwOpcodeType",
    } <= types
    assert ref_dictionary["metadata"]["deploymentName"] == "Ref"


def test_the_dictionary_is_written_atomically_as_json(
    ref_dictionary: dict[str, Any], tmp_path: Path
) -> None:
    path = write_dictionary(ref_dictionary, tmp_path / "sub" / "Ref.json")
    assert json.loads(path.read_text()) == ref_dictionary
    assert [p.name for p in path.parent.iterdir()] == ["Ref.json"]


def test_keyword_instance_names_are_plain_in_the_dictionary(tmp_path: Path) -> None:
    source = (DATA / "probes.yaml").read_text().replace("probe2", "time")
    path = tmp_path / "time.yaml"
    path.write_text(source)
    data = fpp_dictionary(export_topology(load_topology(path)))
    commands = {c["name"]: c for c in data["commands"]}
    assert commands["time.SET"]["opcode"] == 0x2030
    assert [p["name"] for p in commands["time.SET"]["formalParams"]] == ["id", "type"]
    assert commands["time.SET"]["queueFullBehavior"] == "hook"
    assert commands["time.SET"]["priority"] == 7
    assert "time.LABEL" in {p["name"] for p in data["parameters"]}
