"""Run logs on disk, and ``fprimepy log show`` with the console's filters."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from fprimepy import CmdResponse, EventRecord, Severity, Time, TlmRecord
from fprimepy.cli import main
from fprimepy.gds.runlog import RunLog, read_events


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
    (tmp_path / "folder" / "events.jsonl").mkdir(parents=True)
    assert main(["log", "show", str(tmp_path / "folder")]) == 2
    assert "events.jsonl: not a regular file (a folder)" in capsys.readouterr().err
    (tmp_path / "fifo").mkdir()
    os.mkfifo(tmp_path / "fifo" / "events.jsonl")  # reading it would wait for a writer forever
    assert main(["log", "show", str(tmp_path / "fifo")]) == 2
    assert "events.jsonl: not a regular file (a FIFO)" in capsys.readouterr().err


GOOD = {
    "time": 1.5,
    "id": 0x1201,
    "component": "counter",
    "event": "CountSet",
    "severity": "ACTIVITY_HI",
    "args": [7],
    "text": "Count set to 7",
}

#: damaged lines of events.jsonl, each between two good ones: none may stop the reader
DAMAGED: list[bytes] = [
    b"not json",
    b'\xff\xfe{"time": 1}',  # not UTF-8
    json.dumps({**GOOD, "time": "inf"}).encode(),
    json.dumps({**GOOD, "time": 1e300}).encode(),
    json.dumps({**GOOD, "time": 10**400}).encode(),  # no float
    json.dumps({**GOOD, "id": 1}).encode().replace(b'"id": 1', b'"id": 1' + b"0" * 5000),
    json.dumps({**GOOD, "time": -1}).encode(),
    json.dumps({**GOOD, "time": True}).encode(),
    b'{"time": NaN, "component": "c", "event": "E", "severity": "COMMAND"}',
    b"[" * 100_000 + b"]" * 100_000,  # RecursionError in the JSON parser
    json.dumps({**GOOD, "args": json.loads("[" * 500 + "]" * 500)}).encode(),  # deeper than 100
    b"[1, 2, 3]",
    json.dumps({k: v for k, v in GOOD.items() if k != "severity"}).encode(),
    json.dumps({**GOOD, "severity": "LOUD"}).encode(),
    json.dumps({**GOOD, "severity": ["COMMAND"]}).encode(),
    json.dumps({**GOOD, "id": "x"}).encode(),
    json.dumps({**GOOD, "id": 2**40}).encode(),
    json.dumps({**GOOD, "args": "abc"}).encode(),
    json.dumps({**GOOD, "component": {"a": 1}}).encode(),
    b'{"text": "' + b"x" * (2 << 20) + b'"}',  # 2 MB: longer than a log line may be
]


def _damaged_log(folder: Path) -> None:
    folder.mkdir()
    good = json.dumps(GOOD).encode()
    lines = [good]
    for bad in DAMAGED:
        lines += [bad, good]
    # a killed run's last line, half-written
    (folder / "events.jsonl").write_bytes(b"\n".join(lines) + b"\n" + good[:30])
    (folder / "commands.jsonl").write_bytes(
        b'{"time": 1.0, "command": "a.[/b]", "args": [1], "response": "OK"}\n'
        b'{"time": "inf", "command": "a.B", "args": [], "response": "OK"}\n'
        b'{"time": 1.0, "command": "a.B", "args": 5, "response": "OK"}\n\xc3\n'
    )
    (folder / "telemetry.jsonl").write_bytes(
        b'{"time": 1.0, "channel": "a.[/B]", "value": "[/red]"}\n'
        b'{"time": Infinity, "channel": "a.C", "value": 1}\n'
        b'{"time": 2.0, "channel": 7, "value": 1}\n\x80\n'
    )


def test_log_show_skips_and_counts_damaged_lines_and_never_crashes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    _damaged_log(tmp_path / "run")
    assert main(["log", "show", str(tmp_path / "run")]) == 0
    out = capsys.readouterr().out.splitlines()
    good = "1.500000 ACTIVITY_HI counter.CountSet: Count set to 7"
    assert out[:-2] == [good] * (len(DAMAGED) + 1)
    assert out[-2] == f"{len(DAMAGED) + 1} event(s) shown (filter: none)"
    assert out[-1] == (
        f"skipped {len(DAMAGED) + 1} damaged lines (first: {tmp_path}/run/events.jsonl:2: "
        "not JSON: Expecting value (column 1))"
    )
    assert main(["log", "show", str(tmp_path / "run"), "--commands", "--telemetry"]) == 0
    shown = capsys.readouterr().out
    assert "command a.[/b] 1 -> OK" in shown  # not taken for markup
    assert "a.[/B]" in shown and "[/red]" in shown
    assert "command a.B  -> OK" in shown  # a bad time is shown as it is
    assert f"skipped {len(DAMAGED) + 1 + 2 + 3} damaged lines" in shown


def test_log_plot_skips_and_counts_damaged_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "telemetry.jsonl").write_bytes(
        b'{"time": 1.0, "channel": "a.B", "value": 1}\n'
        b"not json\n\xff\xfe\n"
        b'{"time": "inf", "channel": "a.B", "value": 5}\n'
        b'{"time": 1.5, "channel": "a.B"}\n' + b"[" * 100_000 + b"\n"
        b'{"time": 2.0, "channel": "a.B", "value": 3}\n'
        b'{"time": 2.5, "channel": "a.B", "value": 1' + b"0" * 400 + b"}\n"  # no float
        b'{"time": 3.0, "chan'
    )
    out = tmp_path / "b.png"
    assert main(["log", "plot", str(folder), "a.B", "-o", str(out)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        f"wrote {out}",
        f"skipped 7 damaged lines (first: {folder}/telemetry.jsonl:2: not JSON: Expecting value "
        "(column 1))",
    ]
    assert out.read_bytes().startswith(b"\x89PNG")


def test_the_readers_count_what_they_skip(tmp_path: Path) -> None:
    from fprimepy.gds.runlog import Damage

    _damaged_log(tmp_path / "run")
    damage = Damage()
    events = list(read_events(tmp_path / "run", damage))
    assert len(events) == len(DAMAGED) + 1
    assert damage.count == len(DAMAGED) + 1
    reasons = Damage()
    for bad in DAMAGED:
        (tmp_path / "one.jsonl").write_bytes(bad + b"\n")
        list(read_events_of(tmp_path / "one.jsonl", reasons))
    assert reasons.count == len(DAMAGED)


def read_events_of(path: Path, damage: Any) -> list[EventRecord]:
    folder = path.parent / "single"
    folder.mkdir(exist_ok=True)
    (folder / "events.jsonl").write_bytes(path.read_bytes())
    return list(read_events(folder, damage))
