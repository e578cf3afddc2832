"""The ground system's own dictionary writer and fpp-to-dict on the FPP export give the same ids."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fprimepy.fpp import export_topology, fpp_dictionary
from fprimepy.gds.dictionary import Dictionary
from fprimepy.topology import load_topology

REF = Path(__file__).resolve().parents[2] / "topologies" / "ref.yaml"


def ids(data: dict[str, Any]) -> dict[str, dict[str, int]]:
    return {
        "commands": {c["name"]: c["opcode"] for c in data["commands"]},
        "events": {e["name"]: e["id"] for e in data["events"]},
        "channels": {t["name"]: t["id"] for t in data["telemetryChannels"]},
        "parameters": {p["name"]: p["id"] for p in data["parameters"]},
    }


def test_direct_dictionary_and_fpp_to_dict_agree_on_every_id_and_opcode() -> None:
    topology = load_topology(REF)
    direct = Dictionary.from_topology(topology).to_json()
    via_fpp = fpp_dictionary(export_topology(topology))
    assert ids(direct) == ids(via_fpp)
