"""``fprimepy check`` and ``fprimepy run``: exit codes, output, clean stop on SIGTERM."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import pytest

from fprimepy.cli import main

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "topologies" / "ref.yaml"


def test_check_prints_the_summary_and_exits_zero(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COLUMNS", "160")
    assert main(["check", str(REF)]) == 0
    out = capsys.readouterr().out
    assert "signalGen" in out and "fprimepy.components.demo.SignalGen" in out
    assert "11 instances, 57 connections" in out


def test_check_of_a_broken_topology_exits_two_with_file_and_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    broken = tmp_path / "broken.yaml"
    broken.write_text(REF.read_text().replace("-> recorder.valueIn", "-> recorder.valuIn"))
    assert main(["check", str(broken)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(
        f"error: {broken}:23: connection signalGen.valueOut[0] -> recorder.valuIn[0]"
    )
    assert "did you mean 'valueIn'?" in err
    assert "Traceback" not in err


def test_run_with_a_missing_file_exits_two(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "no/such/topology.yaml"]) == 2
    assert "no/such/topology.yaml: cannot read" in capsys.readouterr().err


def test_run_with_a_bad_option_exits_two(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["run", str(REF), "--duration", "soon"])
    assert info.value.code == 2


def test_run_for_a_virtual_duration_prints_dispatcher_and_demo_events(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(REF), "--duration", "3.05", "--virtual-time", "--log-dir", "logs"]) == 0
    out = capsys.readouterr().out
    assert "DIAGNOSTIC  cmdDisp.OpCodeRegistered: Opcode 100 registered to port 0 slot 0" in out
    assert "ACTIVITY_HI counter.Milestone: Count reached 3" in out
    assert "deployment Ref stopped cleanly" in out
    assert (tmp_path / "logs" / "events.jsonl").exists()


def _stamp(out: str, text: str) -> datetime:
    """The UTC time at the start of the first printed line that contains ``text``."""
    line = next(line for line in out.splitlines() if text in line)
    return datetime.strptime(line.split()[0], "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=UTC)


def test_run_on_the_real_clock_prints_and_logs_unix_time_tags(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    before = time.time()
    assert main(["run", str(REF), "--duration", "1.3", "--log-dir", "logs"]) == 0
    after = time.time()
    out = capsys.readouterr().out
    shown = _stamp(out, "counter.Milestone: Count reached 1").timestamp()
    assert before + 0.9 <= shown <= after
    events = (tmp_path / "logs" / "events.jsonl").read_text().splitlines()
    logged = [json.loads(line) for line in events]
    assert logged and all(before <= e["time"] <= after for e in logged)


def test_run_on_virtual_time_starts_its_time_tags_at_the_wall_clock(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    before = time.time()
    assert main(["run", str(REF), "--duration", "3.05", "--virtual-time"]) == 0
    after = time.time()
    out = capsys.readouterr().out
    start = _stamp(out, "cmdDisp.OpCodeRegistered").timestamp()
    assert before - 0.01 <= start <= after
    third = _stamp(out, "counter.Milestone: Count reached 3").timestamp()
    assert abs(third - start - 3.0) < 0.01  # virtual seconds on top of the wall-clock start


def test_run_stops_cleanly_on_sigterm(tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "fprimepy.cli", "run", str(REF)],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    assert proc.stdout is not None
    deadline = time.monotonic() + 30
    line = ""
    while "counter.Milestone" not in line and time.monotonic() < deadline:
        line = proc.stdout.readline()
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert "deployment Ref stopped cleanly" in out
    assert (tmp_path / "ref-params.dat").exists() is False  # nothing was changed, nothing saved
