"""The sequencer component: CS_RUN checks the whole file first, then runs it on the runtime's clock."""

from __future__ import annotations

from pathlib import Path

from fprimepy import CmdResponse, EventRecord, VirtualClock
from fprimepy.topology import Deployment, load_topology
from tests.gds.gdskit import sequencer_topology


async def test_cs_run_runs_the_file_at_its_times(tmp_path: Path) -> None:
    plan = tmp_path / "plan.seq"
    plan.write_text("R00:00:02 counter.Counter_Set 9\nR00:00:01.5 cmdDisp.CMD_NO_OP\n")
    clock = VirtualClock()
    dep = Deployment(load_topology(sequencer_topology(tmp_path)), clock=clock)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        assert await dep.command("cmdSeq.CS_RUN", [str(plan)]) is CmdResponse.OK
        await clock.advance(1.99)
        assert not any(e.name == "CountSet" for e in seen)
        await clock.advance(0.02)
        assert [float(e.time) for e in seen if e.name == "CountSet"] == [2.0]
        await clock.advance(1.5)
        assert dep["counter"].count == 9  # type: ignore[attr-defined]
    texts = [f"{e.qualified_name}: {e.text}" for e in seen if e.instance == "cmdSeq"]
    assert texts == [
        f"cmdSeq.CS_SequenceLoaded: Sequence file {plan} loaded: 2 command(s)",
        f"cmdSeq.CS_CommandComplete: Sequence {plan} line 1: opcode 1202 completed",
        f"cmdSeq.CS_CommandComplete: Sequence {plan} line 2: opcode 100 completed",
        f"cmdSeq.CS_SequenceComplete: Sequence file {plan} complete",
    ]
    assert dep["tlmStore"].value("cmdSeq.CS_CommandsExecuted") == 2  # type: ignore[attr-defined]


async def test_cs_run_runs_an_absolute_utc_time_when_the_time_tags_reach_it(tmp_path: Path) -> None:
    plan = tmp_path / "plan.seq"
    plan.write_text("2026-12-17T05:00:02Z counter.Counter_Set 9\n")
    start = 1_797_483_600.0  # 2026-12-17T05:00:00Z
    clock = VirtualClock(epoch=start)
    dep = Deployment(load_topology(sequencer_topology(tmp_path)), clock=clock)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        assert await dep.command("cmdSeq.CS_RUN", [str(plan)]) is CmdResponse.OK
        await clock.advance(1.99)
        assert not any(e.name == "CountSet" for e in seen)
        await clock.advance(0.02)
        assert [float(e.time) for e in seen if e.name == "CountSet"] == [start + 2.0]


async def test_cs_run_refuses_a_bad_file_with_its_line_and_sends_nothing(tmp_path: Path) -> None:
    plan = tmp_path / "bad.seq"
    plan.write_text("R0 cmdDisp.CMD_NO_OP\nR0 counter.Counter_Sett 1\n")
    dep = Deployment(load_topology(sequencer_topology(tmp_path)), clock=VirtualClock(autojump=True))
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        assert await dep.command("cmdSeq.CS_RUN", [str(plan)]) is CmdResponse.EXECUTION_ERROR
        await dep.clock.sleep(5)
    invalid = [e for e in seen if e.name == "CS_FileInvalid"]
    assert len(invalid) == 1
    assert invalid[0].args[1] == 2
    assert f"{plan}:2:4: unknown command 'counter.Counter_Sett'" in invalid[0].text
    dispatched = [e.args[0] for e in seen if e.name == "OpCodeDispatched"]
    assert dispatched == [0x600]  # only CS_RUN itself


async def test_cs_cancel_stops_a_running_sequence(tmp_path: Path) -> None:
    plan = tmp_path / "slow.seq"
    plan.write_text("R10 cmdDisp.CMD_NO_OP\n")
    clock = VirtualClock()
    dep = Deployment(load_topology(sequencer_topology(tmp_path)), clock=clock)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        assert await dep.command("cmdSeq.CS_RUN", [str(plan)]) is CmdResponse.OK
        assert await dep.command("cmdSeq.CS_RUN", [str(plan)]) is CmdResponse.BUSY
        await clock.advance(1)
        assert await dep.command("cmdSeq.CS_CANCEL") is CmdResponse.OK
        await clock.advance(20)
        assert await dep.command("cmdSeq.CS_CANCEL") is CmdResponse.EXECUTION_ERROR
    names = [e.name for e in seen if e.instance == "cmdSeq"]
    assert names == [
        "CS_SequenceLoaded",
        "CS_SequenceBusy",
        "CS_SequenceCanceled",
        "CS_NoSequenceActive",
    ]
    assert not any(e.name == "NoOpReceived" for e in seen)
