"""Every topology error names the file and the line, and says what is wrong."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.topology import load_topology

HEAD = """\
topology: T
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x100}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x200}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x300}
  prmDb:       {class: fprimepy.components.svc.PrmDb, base_id: 0x400}
  counter:     {class: fprimepy.components.demo.Counter, base_id: 0x1000}
"""
PATTERNS = """\
patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore, param: prmDb}
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "top.yaml"
    path.write_text(text)
    return path


def error_of(path: Path) -> InputError:
    with pytest.raises(InputError) as info:
        load_topology(path)
    return info.value


def test_good_topology_loads_with_pattern_connections(tmp_path: Path) -> None:
    t = load_topology(write(tmp_path, HEAD + PATTERNS))
    assert {c.origin for c in t.connections} == {"command", "event", "telemetry", "param"}
    assert t.graph.number_of_nodes() == 5


def test_malformed_yaml_names_line_and_column(tmp_path: Path) -> None:
    path = write(tmp_path, "topology: T\ninstances:\n  a: {class: x\n")
    err = error_of(path)
    assert str(err).startswith(f"{path}:4:1: malformed YAML")


def test_unknown_class_names_the_class_line_and_suggests(tmp_path: Path) -> None:
    path = write(tmp_path, HEAD.replace("demo.Counter", "demo.Countr") + PATTERNS)
    assert str(error_of(path)) == (
        f"{path}:7:17: instance counter: unknown class 'fprimepy.components.demo.Countr'; did you mean 'Counter'?"
    )


def test_duplicate_instance_name_names_both_lines(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        HEAD + "  counter: {class: fprimepy.components.demo.Counter, base_id: 0x2000}\n" + PATTERNS,
    )
    assert str(error_of(path)) == f"{path}:8:3: duplicate key 'counter' (first defined on line 7)"


def test_overlapping_id_ranges_name_both_instances(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        HEAD + "  other: {class: fprimepy.components.demo.Counter, base_id: 0x1001}\n" + PATTERNS,
    )
    err = str(error_of(path))
    assert err.startswith(f"{path}:8:")
    assert "instance other: ids 0x1001..0x1003 overlap those of counter (0x1000..0x1002)" in err


def test_unknown_key_is_reported_at_its_line(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        HEAD
        + "  x: {class: fprimepy.components.demo.Counter, base_id: 0x3000, qeue_size: 3}\n"
        + PATTERNS,
    )
    assert str(error_of(path)) == f"{path}:8:65: instances.x.qeue_size: unknown key 'qeue_size'"


def test_port_type_mismatch_names_both_ports(tmp_path: Path) -> None:
    text = HEAD + "  rg: {class: fprimepy.components.svc.RateGroup, base_id: 0x500}\n"
    text += "connections:\n  - rg.RateGroupMemberOut[0] -> cmdDisp.compCmdReg[3]\n" + PATTERNS
    path = write(tmp_path, text)
    assert str(error_of(path)) == (
        f"{path}:10: connection rg.RateGroupMemberOut[0] -> cmdDisp.compCmdReg[3]: port type mismatch: "
        "rg.RateGroupMemberOut is Sched, cmdDisp.compCmdReg is CmdReg"
    )


def test_unknown_port_suggests_the_closest(tmp_path: Path) -> None:
    text = HEAD + "  rg: {class: fprimepy.components.svc.RateGroup, base_id: 0x500}\n"
    text += "connections:\n  - rg.RateGroupMemberOut[0] -> counter.schedin\n" + PATTERNS
    assert "counter has no input port 'schedin'; did you mean 'schedIn'?" in str(
        error_of(write(tmp_path, text))
    )


def test_output_index_connected_twice(tmp_path: Path) -> None:
    text = HEAD + "  rg: {class: fprimepy.components.svc.RateGroup, base_id: 0x500}\n"
    text += "connections:\n  - rg.RateGroupMemberOut[0] -> counter.schedIn\n"
    text += "  - rg.RateGroupMemberOut[0] -> tlmStore.Run\n" + PATTERNS
    path = write(tmp_path, text)
    assert str(error_of(path)) == (
        f"{path}:11: output rg.RateGroupMemberOut[0] is connected twice (to counter.schedIn and tlmStore.Run)"
    )


def test_required_special_port_left_unconnected(tmp_path: Path) -> None:
    path = write(
        tmp_path, HEAD + "patterns: {command: cmdDisp, event: eventLogger, param: prmDb}\n"
    )
    err = str(error_of(path))
    assert err.startswith(f"{path}:3:3:")
    assert "instance cmdDisp has telemetry but its telemetry port 'tlmOut' is not connected" in err


def test_cycle_of_synchronous_calls_is_refused(tmp_path: Path) -> None:
    text = """\
topology: Loop
instances:
  a: {class: tests.topology.loops.Relay, base_id: 0x10}
  b: {class: tests.topology.loops.Relay, base_id: 0x20}
connections:
  - a.out -> b.inp
  - b.out -> a.inp
"""
    path = write(tmp_path, text)
    assert str(error_of(path)) == (
        f"{path}:6: cycle of synchronous calls: a -> b -> a (each call would wait on the next forever)"
    )


def test_port_types_of_one_name_are_told_apart_by_their_modules(tmp_path: Path) -> None:
    (tmp_path / "userports").mkdir()
    (tmp_path / "userports" / "__init__.py").write_text(
        "from fprimepy import F32, PassiveComponent, Port, sync_input\n\n\n"
        "class Value(Port):\n    value: F32\n\n\n"
        "class Sink(PassiveComponent):\n"
        "    @sync_input(Value)\n"
        "    def inp(self, index: int, value: float) -> None: ...\n"
    )
    text = (
        HEAD
        + "  gen:  {class: fprimepy.components.demo.SignalGen, base_id: 0x3000, queue_size: 4}\n"
    )
    text += "  sink: {class: userports.Sink, base_id: 0x4000}\n"
    text += "connections:\n  - gen.valueOut -> sink.inp\n" + PATTERNS
    err = str(error_of(write(tmp_path, text)))
    assert err.endswith(
        "port type mismatch: gen.valueOut is fprimepy.components.demo.signal_gen.Value, "
        "sink.inp is userports.Value"
    )
