"""Run logs on disk, and ``fprimepy log show`` with the console's filters."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord, Severity, Time, TlmRecord
from fprimepy.cli import main
from fprimepy.gds.runlog import RunLog


def _write_log(folder: Path) -> None:
    log = RunLog(folder)
    log.event(
        EventRecord(
            0x101,
            "cmdDisp",
            "OpCodeDispatched",
            Severity.COMMAND,
            Time(1, 5),
            (0x1202, 5),
            "Opcode 1202 dispatched to port 5",
        )
    )
    log.event(
        EventRecord(
            0x1201, "counter", "CountSet", Severity.ACTIVITY_HI, Time(1, 9), (7,), "Count set to 7"
        )
    )
    log.event(
        EventRecord(
            0x103,
            "cmdDisp",
            "OpCodeError",
            Severity.WARNING_HI,
            Time(2, 0),
            (0x1011, CmdResponse.VALIDATION_ERROR),
            "Opcode 1011 completed with error VALIDATION_ERROR",
        )
    )
    log.telemetry(TlmRecord(0x1200, "counter", "Count", Time(1, 9), 7))
    log.telemetry(TlmRecord(0x1200, "counter", "Count", Time(3, 0), 8))
    log.command("counter.Counter_Set", [7], CmdResponse.OK, 1.0)
    log.close()


def test_log_show_prints_the_events_with_filters(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COLUMNS", "120")
    _write_log(tmp_path / "run")
    assert main(["log", "show", str(tmp_path / "run")]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [
        "1.000005 COMMAND     cmdDisp.OpCodeDispatched: Opcode 1202 dispatched to port 5",
        "1.000009 ACTIVITY_HI counter.CountSet: Count set to 7",
        "2.000000 WARNING_HI  cmdDisp.OpCodeError: Opcode 1011 completed with error VALIDATION_ERROR",
        "3 event(s) shown (filter: none)",
    ]
    assert main(["log", "show", str(tmp_path / "run"), "-c", "counter", "--commands"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [
        "1.000009 ACTIVITY_HI counter.CountSet: Count set to 7",
        "1.000000 command counter.Counter_Set 7 -> OK",
        "1 event(s) shown (filter: component counter)",
    ]
    assert main(["log", "show", str(tmp_path / "run"), "-s", "warning_lo", "--telemetry"]) == 0
    out = capsys.readouterr().out
    assert "OpCodeError" in out and "CountSet" not in out
    assert "counter.Count" in out and "│ 8 " in out


def test_log_show_refuses_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _write_log(tmp_path / "run")
    assert main(["log", "show", str(tmp_path / "run"), "-s", "WARNIN_HI"]) == 2
    assert "did you mean 'WARNING_HI'?" in capsys.readouterr().err
    assert main(["log", "show", str(tmp_path / "nothing")]) == 2
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "events.jsonl").write_text('{"time": 1}\nnot json\n')
    assert main(["log", "show", str(tmp_path / "broken")]) == 2
    assert "broken/events.jsonl:1:1: bad event entry" in capsys.readouterr().err
