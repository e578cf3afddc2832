"""A real deployment (topologies/ref.yaml) on a virtual clock: start, command, fault, clean stop."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from fprimepy import CmdResponse, EventRecord, ParamValid, VirtualClock
from fprimepy.topology import Deployment, StartError, load_topology
from tests.core.parts import Sink, Source

REF = Path(__file__).resolve().parents[2] / "topologies" / "ref.yaml"


def ref(tmp_path: Path, **extra: Any) -> Deployment:
    overrides = {"prmDb": {"path": str(tmp_path / "params.dat")}, **extra}
    return Deployment(load_topology(REF), clock=VirtualClock(autojump=True), overrides=overrides)


def names(events: list[EventRecord]) -> list[str]:
    return [e.qualified_name for e in events]


async def test_ref_deployment_runs_and_the_rate_groups_drive_the_demo_components(
    tmp_path: Path,
) -> None:
    dep = ref(tmp_path)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    await dep.run(duration=3.05)
    assert "cmdDisp.OpCodeRegistered" in names(seen)
    assert [e.text for e in seen if e.name == "Milestone"] == [
        "Count reached 1",
        "Count reached 2",
        "Count reached 3",
    ]
    store = dep["tlmStore"]
    assert store.value("counter.Count") == 3  # type: ignore[attr-defined]
    assert store.value("signalGen.Type").name == "SINE"  # type: ignore[attr-defined]
    assert store.value("recorder.Samples") >= 29  # type: ignore[attr-defined]


async def test_command_goes_through_the_dispatcher_with_its_events_in_order(tmp_path: Path) -> None:
    dep = ref(tmp_path)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        assert await dep.command("cmdDisp.CMD_NO_OP") is CmdResponse.OK
        assert (
            await dep.command("signalGen.SignalGen_Settings", [2.0, 0.5, "SQUARE"])
            is CmdResponse.OK
        )
        assert (
            await dep.command("signalGen.SignalGen_Settings", [-1.0, 0.5, "SQUARE"])
            is CmdResponse.VALIDATION_ERROR
        )
        assert await dep.command(0x7777) is CmdResponse.INVALID_OPCODE
        await dep.clock.sleep(0.5)
    flow = [n for n in names(seen) if not n.endswith("OpCodeRegistered")]
    assert flow[:3] == [
        "cmdDisp.OpCodeDispatched",
        "cmdDisp.NoOpReceived",
        "cmdDisp.OpCodeCompleted",
    ]
    assert "signalGen.SettingsChanged" in flow
    assert [e.text for e in seen if e.name == "OpCodeError"] == [
        "Opcode 1011 completed with error VALIDATION_ERROR"
    ]
    assert [e.text for e in seen if e.name == "InvalidCommand"] == ["Invalid opcode 7777 received"]


async def test_parameters_set_and_saved_survive_a_restart(tmp_path: Path) -> None:
    dep = ref(tmp_path)
    async with dep.running():
        assert await dep.command("signalGen.FREQUENCY_PRM_SET", [2.5]) is CmdResponse.OK
        assert await dep.command("signalGen.FREQUENCY_PRM_SAVE") is CmdResponse.OK
        assert await dep.command("prmDb.PRM_SAVE_FILE") is CmdResponse.OK
    again = ref(tmp_path)
    async with again.running():
        frequency = again["signalGen"].params["FREQUENCY"]
        assert (frequency.value, frequency.valid) == (2.5, ParamValid.VALID)
        assert again["signalGen"].params["AMPLITUDE"].valid is ParamValid.DEFAULT


async def test_a_damaged_parameter_file_is_reported_and_defaults_are_used(tmp_path: Path) -> None:
    (tmp_path / "params.dat").write_bytes(b"\x00\x01\x02\x03\xa5garbage")
    dep = ref(tmp_path)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        await dep.clock.sleep(0.1)
        assert dep["signalGen"].params["FREQUENCY"].valid is ParamValid.DEFAULT
    (error,) = [e for e in seen if e.name == "PrmFileReadError"]
    assert error.severity.name == "WARNING_HI"
    assert "CRC mismatch" in error.text


async def test_clean_stop_drains_queues_runs_shutdown_and_flushes_the_event_log(
    tmp_path: Path,
) -> None:
    log_dir = tmp_path / "logs"
    dep = ref(tmp_path, eventLogger={"log_dir": str(log_dir)}, tlmStore={"log_dir": str(log_dir)})
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        await dep.command("signalGen.FREQUENCY_PRM_SET", [1.5])
        await dep.command("signalGen.FREQUENCY_PRM_SAVE")
        await dep.clock.sleep(1.0)
    assert all(len(c._queue or ()) == 0 for c in dep.instances.values())
    lines = (log_dir / "events.jsonl").read_text().splitlines()
    assert len(lines) == len(seen)
    assert (
        json.loads(lines[-1])["event"] == "PrmFileSaveComplete"
    )  # saved on shutdown, logged, flushed
    assert (tmp_path / "params.dat").exists()
    assert (log_dir / "telemetry.jsonl").read_text().count("counter.Count") == 1


FAULTY = """\
topology: Faulty
clock: virtual
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x000}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x100}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x400}
  src:         {class: tests.core.parts.Source, base_id: 0x200}
  sink:        {class: tests.core.parts.Sink, base_id: 0x300, queue_size: 100}
connections:
  - src.out[0] -> sink.strict
  - src.out[1] -> sink.explode
patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore}
"""


async def test_a_raising_handler_is_an_event_and_the_rest_keeps_running(tmp_path: Path) -> None:
    path = tmp_path / "faulty.yaml"
    path.write_text(FAULTY)
    dep = Deployment(load_topology(path))
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        src, sink = dep["src"], dep["sink"]
        assert isinstance(src, Source)
        assert isinstance(sink, Sink)
        for i in range(10):
            src.out[0](i)
            src.out[1](i)
        await dep.clock.sleep(0.1)
    faults = [e for e in seen if e.name == "HandlerFault"]
    assert len(faults) == 10
    assert faults[0].text == "sink.explode raised RuntimeError: bad value 0"
    assert sink.got == [("strict", i) for i in range(10)]


async def test_fatal_policy_makes_a_fault_end_the_deployment(tmp_path: Path) -> None:
    path = tmp_path / "faulty.yaml"
    path.write_text(FAULTY.replace("clock: virtual", "clock: virtual\nfault_policy: fatal"))
    dep = Deployment(load_topology(path))
    with pytest.raises(ExceptionGroup) as info:
        async with dep.running():
            src = dep["src"]
            assert isinstance(src, Source)
            src.out[1](1)
            await dep.clock.sleep(0.1)
    assert info.group_contains(RuntimeError, match="bad value 1")


BROKEN_START = """\
topology: BrokenStart
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x000}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x100}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x400}
  bad: {class: tests.topology.loops.FailsToStart, base_id: 0x200}
patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore}
"""


async def test_a_component_failing_to_start_is_named(tmp_path: Path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(BROKEN_START)
    dep = Deployment(load_topology(path), clock=VirtualClock())
    with pytest.raises(ExceptionGroup) as info:
        async with dep.running():
            pass
    assert info.group_contains(StartError, match=r"bad failed to start: OSError: no device")


def test_two_deployments_with_same_named_packages_each_load_their_own(tmp_path: Path) -> None:
    for folder, value in (("one", 1), ("two", 2)):
        (tmp_path / folder / "local").mkdir(parents=True)
        (tmp_path / folder / "local" / "__init__.py").write_text(
            f"from fprimepy.components.demo import Counter\n\n\nclass Local(Counter):\n    VALUE = {value}\n"
        )
        (tmp_path / folder / "top.yaml").write_text(
            "topology: T\ninstances:\n"
            "  cmdDisp: {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x100}\n"
            "  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x200}\n"
            "  tlmStore: {class: fprimepy.components.svc.TelemetryStore, base_id: 0x300}\n"
            "  prmDb: {class: fprimepy.components.svc.PrmDb, base_id: 0x400}\n"
            "  local: {class: local.Local, base_id: 0x1000}\n"
            "patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore, param: prmDb}\n"
        )
    first = load_topology(tmp_path / "one" / "top.yaml").classes["local"]
    second = load_topology(tmp_path / "two" / "top.yaml").classes["local"]
    assert (first.VALUE, second.VALUE) == (1, 2)  # type: ignore[attr-defined]


async def test_stopping_while_an_async_handler_waits_does_not_hang(tmp_path: Path) -> None:
    path = tmp_path / "slow.yaml"
    path.write_text(
        "topology: Slow\nclock: virtual\ninstances:\n"
        "  cmdDisp: {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x100}\n"
        "  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x200}\n"
        "  tlmStore: {class: fprimepy.components.svc.TelemetryStore, base_id: 0x300}\n"
        "  prmDb: {class: fprimepy.components.svc.PrmDb, base_id: 0x400}\n"
        "  thermo: {class: tests.core.parts.Thermostat, base_id: 0x1000}\n"
        "patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore, param: prmDb}\n"
    )
    dep = Deployment(load_topology(path))
    async with dep.running():
        future = dep["cmdDisp"].submit(dep.command_entry("thermo.SLOW").opcode, [1e6])  # type: ignore[attr-defined]
        await dep.clock.sleep(1.0)
    assert not future.done() or future.cancelled() or future.result() is not None
