"""``fprimepy demo``: the event log on the terminal, the files, bad names."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import GifImagePlugin, Image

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
        assert isinstance(gif, GifImagePlugin.GifImageFile)
        assert gif.n_frames == 71  # one a second of the 70 s scenario, and t = 0
        gif.seek(35)
        assert gif.size[0] >= 500


def test_an_unknown_demo_exits_two_with_the_closest_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["demo", "rescapp", "--out", str(tmp_path / "x")]) == 2
    assert "unknown demo 'rescapp'; did you mean 'rescap'?" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_any_mission_file_runs_with_a_scenario_and_duration_given(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from fprimepy.demos import SPECS

    monkeypatch.setenv("COLUMNS", "200")
    scenario = tmp_path / "mine.yaml"
    scenario.write_text(
        "robots:\n  Rescar: {vehicle: ground, speed: 25}\n"
        "timeline:\n  - {at: 5, set: {find_casualty: true}}\n",
        encoding="utf-8",
    )
    out = tmp_path / "car"
    spec = str(SPECS / "rescar" / "rescar.yaml")
    code = main(
        [
            "demo",
            spec,
            "--scenario",
            str(scenario),
            "--duration",
            "12",
            "--out",
            str(out),
            "--no-gif",
        ]
    )
    assert code == 0
    text = capsys.readouterr().out
    assert (
        "rescarExecutor.ENV_UPDATE: >> [Rescar] Environment Sensor Updates: find_casualty = 1"
        in text
    )
    assert "rescar: 12.1 s simulated" in text
    assert (out / "trajectories.png").is_file() and not (out / "run.gif").exists()


def test_a_mission_file_without_a_scenario_runs_in_a_generated_environment(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from fprimepy.demos import SPECS

    # was refused: "no scenario (give --scenario FILE)"
    monkeypatch.setenv("COLUMNS", "200")
    spec = str(SPECS / "rescar" / "rescar.yaml")
    out = tmp_path / "x"
    args = ["demo", spec, "--out", str(out), "--duration", "30", "--seed", "1", "--no-gif"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert (
        "no scenario: a generated environment is used (seed 1, 30 s; each sensor changed now "
        "and then, only as the strategy accepts)"
    ) in text
    assert "rescar: 30.1 s simulated" in text
    assert "rescarExecutor.ENV_UPDATE: >> [Rescar] Environment Sensor Updates:" in text
    assert (out / "generated-scenario.yaml").is_file()


def test_a_scenario_file_that_is_not_there_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fprimepy.demos import SPECS

    spec = str(SPECS / "rescar" / "rescar.yaml")
    missing = tmp_path / "nope.yaml"
    assert main(["demo", spec, "--scenario", str(missing), "--out", str(tmp_path / "x")]) == 2
    assert f"{missing}: no such scenario file" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_real_time_follows_the_wall_clock(tmp_path: Path) -> None:
    from fprimepy.demos import run_demo

    ground = tmp_path / "ground.yaml"  # no take-off to wait for: a ground robot starts in 1 s
    ground.write_text(
        "robots:\n  Patrol: {vehicle: ground}\n  Alarm: {vehicle: ground}\n", encoding="utf-8"
    )
    result = run_demo(
        "alarm", tmp_path, scenario=ground, duration=2.5, real_time=True, gif=False, strategy=False
    )
    assert 2.5 <= result.simulated < 3.0
    assert result.wall >= 2.4
    assert len(result.events_named("STARTFINISHED")) == 2


def test_a_run_shorter_than_the_take_off_ends_once_the_drones_are_up(tmp_path: Path) -> None:
    from fprimepy.demos import run_demo

    result = run_demo("rescap", tmp_path, duration=3, trajectories=False, gif=False, strategy=False)
    (up,) = result.events_named("STARTFINISHED")
    assert float(up.time) == 9.0 and result.events[-1].name == "STOP_RECV"
