"""Command sequences: every bad line refused with file:line:col before anything is sent; a good
one runs at the times it names, on the virtual clock."""

from __future__ import annotations

import asyncio
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord, VirtualClock
from fprimepy.cli import main
from fprimepy.errors import InputError
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.ground import LocalGround
from fprimepy.gds.sequence import parse_sequence, run_sequence
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF, ref_deployment

GOOD = """\
; the reference deployment, step by step
R00:00:01.000 cmdDisp.CMD_NO_OP
R00:00:02.5   counter.Counter_Set 5          # relative to the previous command
1970-001T00:00:10.000 signalGen.SignalGen_Settings 2.0, 0.5, SQUARE
R1 cmdDisp.CMD_NO_OP_STRING "semi;colon and # hash"
"""


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


@pytest.mark.parametrize(
    ("line", "col", "message"),
    [
        (
            "R00:00:01 cmdDisp.CMD_NOOP",
            11,
            "unknown command 'cmdDisp.CMD_NOOP'; did you mean 'cmdDisp.CMD_NO_OP'?",
        ),
        ("T00:00:01 cmdDisp.CMD_NO_OP", 1, "bad time 'T00:00:01'"),
        ("R00:00:01 counter.Counter_Set", 30, "counter.Counter_Set takes 1 argument(s), got 0"),
        ("R00:00:01 counter.Counter_Set 1 2", 33, "takes 1 argument(s), got 2"),
        (
            "R00:00:01 counter.Counter_Set -4",
            31,
            "value (U32): input should be greater than or equal to 0",
        ),
        (
            "R0 signalGen.SignalGen_Settings 1 2 SQURE",
            37,
            "type must be one of SINE, SQUARE, TRIANGLE, not 'SQURE'",
        ),
        ('R0 cmdDisp.CMD_NO_OP_STRING "open', 29, "unterminated string"),
        ("R0", 3, "a time needs a command after it"),
    ],
)
def test_a_bad_line_is_refused_with_its_line_and_column(
    ref_dict: Dictionary, line: str, col: int, message: str
) -> None:
    text = "; header\nR0 cmdDisp.CMD_NO_OP\n" + line + "\n"
    with pytest.raises(InputError) as info:
        parse_sequence(text, ref_dict, "plan.seq")
    assert str(info.value).startswith(f"plan.seq:3:{col}: ")
    assert message in info.value.message
    assert info.value.context().splitlines()[1] == line


def test_a_good_sequence_parses_with_comments_quotes_and_times(ref_dict: Dictionary) -> None:
    seq = parse_sequence(GOOD, ref_dict, "good.seq")
    assert [(s.line, s.relative, s.time) for s in seq.steps] == [
        (2, True, 1.0),
        (3, True, 2.5),
        (4, False, 10.0),
        (5, True, 1.0),
    ]
    assert seq.steps[3].values == ("semi;colon and # hash",)
    assert seq.steps[2].values[2].name == "SQUARE"


async def test_a_sequence_runs_at_the_times_it_names_on_the_virtual_clock(
    tmp_path: Path, ref_dict: Dictionary
) -> None:
    clock = VirtualClock()
    dep = ref_deployment(tmp_path, clock)
    dispatched: list[tuple[float, int]] = []

    def watch(record: EventRecord) -> None:
        if record.name == "OpCodeDispatched":
            dispatched.append((float(record.time), int(record.args[0])))

    dep.on_event(watch)
    seq = parse_sequence(GOOD, ref_dict, "good.seq")
    async with dep.running():
        task = asyncio.create_task(run_sequence(seq, LocalGround(dep, ref_dict)))
        await clock.advance(0.999)
        assert dispatched == []
        await clock.advance(0.002)
        assert dispatched == [(1.0, 0x100)]
        await clock.advance(2.498)
        assert len(dispatched) == 1
        await clock.advance(0.002)
        assert dispatched[-1] == (3.5, 0x1202)
        await clock.advance(6.49)
        assert len(dispatched) == 2
        await clock.advance(0.02)
        assert dispatched[-1] == (10.0, 0x1011)
        await clock.advance(1.0)
        result = await asyncio.wait_for(task, 1)
    assert result.ok
    assert [r for _, r, _ in result.responses] == [CmdResponse.OK] * 4
    assert dispatched[-1] == (11.0, 0x101)


async def test_a_failing_command_stops_the_sequence(tmp_path: Path, ref_dict: Dictionary) -> None:
    dep = ref_deployment(tmp_path, VirtualClock(autojump=True))
    text = "R0 signalGen.SignalGen_Settings -1 1 SINE\nR1 cmdDisp.CMD_NO_OP\n"
    async with dep.running():
        result = await run_sequence(parse_sequence(text, ref_dict), LocalGround(dep, ref_dict))
    assert result.failed is not None
    assert result.failed[0].line == 1 and result.failed[1] is CmdResponse.VALIDATION_ERROR
    assert len(result.responses) == 1


def test_seq_cli_refuses_a_bad_file_and_sends_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    plan = tmp_path / "plan.seq"
    plan.write_text("R0 cmdDisp.CMD_NO_OP\nR1 counter.Counter_Set five\n")
    assert main(["seq", "run", str(plan), str(REF), "--virtual-time"]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith(
        f"error: {plan}:2:24: value must be an integer (U32), not 'five'"
    )
    assert "cmdDisp.CMD_NO_OP: OK" not in captured.out


def test_seq_cli_runs_a_good_file_in_process(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    plan = tmp_path / "plan.seq"
    plan.write_text(GOOD)
    assert main(["seq", "check", str(plan), str(REF)]) == 0
    assert "4 command(s), OK" in capsys.readouterr().out
    assert main(["seq", "run", str(plan), str(REF), "--virtual-time"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"1.000000 {plan}:2 cmdDisp.CMD_NO_OP: OK"
    assert out[2] == f"10.000000 {plan}:4 signalGen.SignalGen_Settings: OK"
    assert out[-1] == f"sequence {plan}: done"
