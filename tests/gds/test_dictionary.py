"""The JSON dictionary: runtime ids and opcodes, fpp-to-dict's shape, and fprime-gds reading it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.gds.dictionary import Dictionary, load_dictionary
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


def test_ids_are_instance_base_id_plus_relative_id(ref_dict: Dictionary) -> None:
    assert ref_dict.commands["cmdDisp.CMD_NO_OP"].opcode == 0x100
    assert ref_dict.commands["counter.Counter_Set"].opcode == 0x1202  # after STEP_PRM_SET/SAVE
    assert ref_dict.commands["counter.STEP_PRM_SET"].kind == "set"
    assert ref_dict.commands["signalGen.SignalGen_Toggle"].opcode == 0x1010
    assert ref_dict.events["cmdDisp.OpCodeDispatched"].id == 0x101
    assert ref_dict.events["cmdDisp.OpCodeCompleted"].id == 0x102
    assert ref_dict.channels["counter.Count"].id == 0x1200


def test_json_has_fpp_to_dict_shape_with_framework_types(ref_dict: Dictionary) -> None:
    data = ref_dict.to_json()
    assert data["metadata"]["deploymentName"] == "Ref"
    settings = next(c for c in data["commands"] if c["name"] == "signalGen.SignalGen_Settings")
    assert settings["formalParams"][2] == {
        "name": "type",
        "type": {"name": "fprimepy.components.demo.SignalType", "kind": "qualifiedIdentifier"},
        "ref": False,
    }
    types = {t["qualifiedName"]: t for t in data["typeDefinitions"]}
    assert types["fprimepy.components.demo.SignalType"]["enumeratedConstants"][1] == {
        "name": "SQUARE",
        "value": 1,
    }
    assert types["FwPacketDescriptorType"]["underlyingType"]["name"] == "U16"
    assert types["ComCfg.Apid"]["enumeratedConstants"][2] == {"name": "FW_PACKET_LOG", "value": 2}
    string_arg = next(c for c in data["commands"] if c["name"] == "cmdDisp.CMD_NO_OP_STRING")
    assert string_arg["formalParams"][0]["type"] == {"name": "string", "kind": "string", "size": 40}


def test_reading_the_json_back_gives_the_same_ids_and_types(
    ref_dict: Dictionary, tmp_path: Path
) -> None:
    path = tmp_path / "dict.json"
    ref_dict.write(path)
    again = load_dictionary(path)
    assert {c.name: c.opcode for c in again.commands.values()} == {
        c.name: c.opcode for c in ref_dict.commands.values()
    }
    arg = again.commands["signalGen.SignalGen_Settings"].args[2]
    assert arg.enum is not None and [m.name for m in arg.enum] == ["SINE", "SQUARE", "TRIANGLE"]
    assert again.commands["cmdDisp.CMD_NO_OP_STRING"].args[0].type_name == "string size 40"


def test_fprime_gds_loads_the_dictionary(ref_dict: Dictionary, tmp_path: Path) -> None:
    pytest.importorskip("fprime_gds", reason="fprime-gds is not installed")
    from fprime_gds.common.loaders.cmd_json_loader import CmdJsonLoader
    from fprime_gds.common.loaders.event_json_loader import EventJsonLoader

    path = tmp_path / "dict.json"
    ref_dict.write(path)
    commands, _, _ = CmdJsonLoader(str(path)).construct_dicts(str(path))
    events, _, _ = EventJsonLoader(str(path)).construct_dicts(str(path))
    assert commands[0x1202].get_full_name() == "counter.Counter_Set"
    assert events[0x102].get_full_name() == "cmdDisp.OpCodeCompleted"


def test_dict_cli_writes_the_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out" / "dict.json"
    assert main(["dict", str(REF), "-o", str(out)]) == 0
    assert json.loads(out.read_text())["metadata"]["deploymentName"] == "Ref"
    assert capsys.readouterr().out.startswith(f"wrote {out}: 16 commands")


def test_dict_cli_on_a_bad_topology_exits_two_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        REF.read_text().replace(
            "fprimepy.components.demo.Counter", "fprimepy.components.demo.Countr"
        )
    )
    out = tmp_path / "dict.json"
    assert main(["dict", str(bad), "-o", str(out)]) == 2
    assert "did you mean 'Counter'?" in capsys.readouterr().err
    assert not out.exists()


def test_a_malformed_dictionary_is_an_input_error(tmp_path: Path) -> None:
    path = tmp_path / "dict.json"
    path.write_text('{"commands": [{"name": "a.B"}], "events": [], "telemetryChannels": []}')
    with pytest.raises(Exception, match="malformed dictionary"):
        load_dictionary(path)
