"""``fprimepy demo``: the event log on the terminal, the files, bad names."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from fprimepy.cli import main


def test_demo_alarm_prints_the_log_and_writes_every_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    out = tmp_path / "alarm"
    assert main(["demo", "alarm", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "patrolExecutor.INIT_SUCC: [Patrol] Strategy initializes successfully." in text
    assert (
        "alarmExecutor.ENV_UPDATE: >> [Alarm] Environment Sensor Updates: a_find_enemy = 1" in text
    )
    assert "patrolExecutor.STOP_RECV: [Patrol] Simulation Stopped --" in text
    assert "OpCodeRegistered" not in text and "CONTROL_SENT" not in text  # diagnostics hidden
    assert "x real time" in text
    for name in (
        "events.jsonl",
        "trajectories.png",
        "trajectories.json",
        "run.gif",
        "Alarm-strategy.dot",
        "Alarm-strategy.png",
        "Patrol-strategy.png",
    ):
        assert (out / name).is_file(), name
    assert (
        (out / "Patrol-strategy.dot").read_text(encoding="utf-8").startswith('digraph "Patrol" {')
    )
    events = [
        json.loads(line) for line in (out / "events.jsonl").read_text(encoding="utf-8").splitlines()
    ]
    assert any(e["event"] == "SIGNAL_SENT" and e["component"] == "patrolExecutor" for e in events)
    with Image.open(out / "run.gif") as gif:
        assert gif.n_frames == 71  # one a second of the 70 s scenario, and t = 0
        gif.seek(35)
        assert gif.size[0] >= 500


def test_an_unknown_demo_exits_two_with_the_closest_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["demo", "rescapp", "--out", str(tmp_path / "x")]) == 2
    assert "unknown demo 'rescapp'; did you mean 'rescap'?" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
