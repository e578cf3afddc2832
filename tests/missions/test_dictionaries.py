"""Surface (d) of the conformance matrix: for every mission deployment, the dictionary the real
``fpp-to-dict`` makes of ``fprimepy fpp export --dictionary`` equals ``fprimepy dict``: the same
commands, events, channels and parameters, with the same ids, opcodes, names and argument types."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from fprimepy.cli import main
from tests.missions.conftest import MISSIONS

#: the mission's own events that must be in its dictionary, under their instances
RESCAP_EVENTS = {
    "resCapExecutor.INIT_SUCC",
    "resCapExecutor.START_RECV",
    "resCapExecutor.SHOW_TRANSITION",
    "resCapExecutor.ENV_UPDATE",
    "envManager.ENV_SET",
    "resCapMove.MOVEFINISHED",
}


def _type(t: dict[str, Any]) -> str:
    return (
        str(t["name"]) if t.get("kind") == "qualifiedIdentifier" else f"{t['name']}:{t.get('size')}"
    )


def _args(entry: dict[str, Any]) -> tuple[tuple[str, str], ...]:
    return tuple((p["name"], _type(p["type"])) for p in entry.get("formalParams", []))


def summary(data: dict[str, Any]) -> dict[str, Any]:
    """What a ground system reads from a dictionary, in comparable form."""
    used: set[str] = set()

    def note(t: dict[str, Any]) -> str:
        used.add(str(t["name"]))
        return _type(t)

    commands = {c["name"]: (c["opcode"], c["commandKind"], _args(c)) for c in data["commands"]}
    events = {
        e["name"]: (e["id"], e["severity"], e.get("format"), _args(e)) for e in data["events"]
    }
    channels = {t["name"]: (t["id"], note(t["type"])) for t in data["telemetryChannels"]}
    params = {p["name"]: (p["id"], note(p["type"])) for p in data["parameters"]}
    for entry in [*data["commands"], *data["events"]]:
        for p in entry.get("formalParams", []):
            note(p["type"])
    enums = {
        t["qualifiedName"]: tuple((c["name"], c["value"]) for c in t["enumeratedConstants"])
        for t in data["typeDefinitions"]
        if t["kind"] == "enum" and t["qualifiedName"] in used
    }
    return {
        "commands": commands,
        "events": events,
        "channels": channels,
        "parameters": params,
        "enums": enums,
    }


def dictionaries(folder: Path, out: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    topology = str(folder / "topology.yaml")
    assert main(["dict", topology, "-o", str(out / "dict.json")]) == 0
    assert (
        main(
            [
                "fpp",
                "export",
                topology,
                "-o",
                str(out / "fpp"),
                "--dictionary",
                str(out / "fpp.json"),
            ]
        )
        == 0
    )
    direct = json.loads((out / "dict.json").read_text())
    via_fpp = json.loads((out / "fpp.json").read_text())
    return direct, via_fpp


@pytest.mark.parametrize("name", sorted(MISSIONS))
def test_fpp_to_dict_and_fprimepy_dict_agree_on_the_mission(
    name: str, generated: Callable[[str], Path], tmp_path: Path
) -> None:
    direct, via_fpp = dictionaries(generated(name), tmp_path)
    ours, theirs = summary(direct), summary(via_fpp)
    for kind in ours:
        assert ours[kind] == theirs[kind], f"{name}: {kind} differ"
    own = [e for e in ours["events"] if not e.endswith(".HandlerFault")]
    assert any("Executor.SHOW_TRANSITION" in e for e in own), f"{name}: no mission events"


def test_the_rescap_dictionary_lists_the_missions_own_events_under_their_instances(
    generated: Callable[[str], Path], tmp_path: Path
) -> None:
    direct, via_fpp = dictionaries(generated("rescap"), tmp_path)
    assert {e["name"] for e in direct["events"]} >= RESCAP_EVENTS
    assert {e["name"] for e in via_fpp["events"]} >= RESCAP_EVENTS
    set_env = next(c for c in direct["commands"] if c["name"] == "envManager.SET_ENV")
    assert [p["name"] for p in set_env["formalParams"]] == ["sensor", "value"]
