"""Scenario files: the timeline and the robots' vehicles, and the errors for bad ones."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.sim import Step, load_scenario, prepare

SPECS = Path(__file__).resolve().parents[2] / "specs"


def test_every_shipped_scenario_loads() -> None:
    for name in ("rescap", "rescap-rescar", "alarm", "landmine"):
        scenario = load_scenario(SPECS / name / "scenario.yaml")
        assert scenario.duration > 0 and scenario.timeline
    rescap = load_scenario(SPECS / "rescap" / "scenario.yaml")
    assert rescap.robot("ResCap").avoid == ("nofly",)
    assert rescap.timeline[0] == Step(24.0, (("enemy", True),), rescap.timeline[0].line)


def test_a_bare_list_is_a_timeline_in_time_order(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(
        "- {at: 12.5, set: {enemy: true}}\n- {at: 3, set: {enemy: false}}\n", encoding="utf-8"
    )
    scenario = load_scenario(path)
    assert [s.at for s in scenario.timeline] == [3.0, 12.5]
    assert scenario.timeline[1].set == (("enemy", True),) and scenario.timeline[1].line == 1


@pytest.mark.parametrize(
    ("text", "message", "line"),
    [
        ("- {at: -1, set: {enemy: true}}\n", "at must be at least 0", 1),
        ("- {at: 1, set: {enemy: 1}}\n", "the value must be true or false", 1),
        ("- {at: 1, sett: {enemy: true}}\n", "a timeline step is", 1),
        ("duration: 10\nrobot: {}\n", "unknown key 'robot'", 2),
        ("robots:\n  R:\n    vehicle: boat\n", "vehicle must be one of quadrotor, ground", 3),
        ("robots:\n  R:\n    sped: 3\n", "did you mean 'speed'", 3),
        ("robots:\n  R:\n    speed: 0\n", "speed must be positive", 3),
    ],
)
def test_bad_scenarios_say_what_and_where(
    tmp_path: Path, text: str, message: str, line: int
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError, match=message) as caught:
        load_scenario(path)
    assert str(caught.value).startswith(f"{path}:{line}:")


def test_unknown_sensors_and_robots_are_refused_before_anything_runs(tmp_path: Path) -> None:
    from fprimepy.codegen import generate

    folder = tmp_path / "deployment"
    generate(SPECS / "rescap" / "rescap.yaml", folder, title="ResCap")
    bad = tmp_path / "bad.yaml"
    bad.write_text("timeline:\n  - {at: 1, set: {enemmy: true}}\n", encoding="utf-8")
    with pytest.raises(InputError, match="unknown sensor 'enemmy'; did you mean 'enemy'") as caught:
        prepare(folder, load_scenario(bad), tmp_path / "out")
    assert str(caught.value).startswith(f"{bad}:2:")
    for text, message in (
        (
            "robots:\n  ResCup: {vehicle: quadrotor}\n",
            "unknown robot 'ResCup' in the scenario; did you mean 'ResCap'",
        ),
        (
            "robots:\n  ResCap: {avoid: [nofli]}\n",
            "unknown region 'nofli' to avoid; did you mean 'nofly'",
        ),
        (
            "robots:\n  ResCap: {actions: {atack: photo}}\n",
            "has no action 'atack'; did you mean 'attack'",
        ),
    ):
        bad.write_text(text, encoding="utf-8")
        with pytest.raises(InputError, match=message) as caught:
            prepare(folder, load_scenario(bad), tmp_path / "out")
        assert str(caught.value).startswith(f"{bad}:2:")
    assert not (tmp_path / "out").exists()
