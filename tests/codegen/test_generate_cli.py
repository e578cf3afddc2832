"""``fprimepy generate`` on the command line: a team with its node split, then clean."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from fprimepy.cli import main

ROOT = Path(__file__).resolve().parents[2]
TEAM = ROOT / "specs" / "rescap-rescar" / "team.yaml"


def test_generate_a_team_with_nodes_then_clean(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "dep"
    assert main(["generate", str(TEAM), "--deployment", str(folder), "--nodes", "--no-verify"]) == 0
    out = capsys.readouterr().out
    assert "team rescue: 2 robots, 2 link(s)" in out
    split = yaml.safe_load((folder / "distributed.yaml").read_text())
    assert split["instances"]["resCapExecutor"]["node"] == "rescap"
    assert split["instances"]["resCarExecutor"]["node"] == "rescar"
    assert split["instances"]["cmdDisp"]["node"] == "ground"
    assert main(["generate", "--mode", "clean", "--deployment", str(folder)]) == 0
    left = sorted(str(p.relative_to(folder)) for p in folder.rglob("*.py"))
    assert left == [
        "rescap/actions/attack.py",
        "rescap/actions/attack_over.py",
        "rescap/actions/take_photo.py",
        "rescar/actions/any_region.py",
    ]
    assert not (folder / "distributed.yaml").exists()


def test_clean_of_a_folder_that_is_not_a_deployment_exits_two(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["generate", "--mode", "clean", "--deployment", str(tmp_path)]) == 2
    assert "is not a fprimepy deployment" in capsys.readouterr().err


def test_nodes_with_a_scenario_for_another_robot_name_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The scenario names ``ResCap``; without ``--title`` the mission is ``Rescap``: refused, with
    the fix, before any file is written."""
    folder = tmp_path / "dep"
    spec = Path(__file__).resolve().parents[2] / "specs" / "rescap" / "rescap.yaml"
    assert main(["generate", str(spec), "-d", str(folder), "--nodes", "--no-verify"]) == 2
    err = capsys.readouterr().err
    assert "scenario.yaml:7: the scenario's robot is 'ResCap'" in err
    assert "generate with --title ResCap" in err
    assert not folder.exists()


def _strategy_files(folder: Path) -> list[str]:
    return sorted(p.name for p in (folder / "rescap" / "config").glob("strategy*"))


def test_the_strategy_kind_is_chosen_reused_and_switched_without_stale_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = str(ROOT / "specs" / "rescap" / "rescap.yaml")
    folder = tmp_path / "dep"
    assert main(["generate", spec, "-d", str(folder)]) == 0  # auto: small, so explicit
    assert "strategy: 95 states\n" in capsys.readouterr().out
    assert _strategy_files(folder) == ["strategy.aut", "strategy.json"]
    assert main(["generate", spec, "-d", str(folder), "--strategy", "symbolic"]) == 0
    out = capsys.readouterr().out
    assert "strategy: 119 states, symbolic (run on BDDs)\n" in out
    assert _strategy_files(folder) == ["strategy.bdd.json"]
    manifest = yaml.safe_load((folder / "fprimepy-deployment.yaml").read_text())
    (entry,) = manifest["missions"]
    assert "rescap/config/strategy.bdd.json" in entry["generated"]
    assert "rescap/config/strategy.json" not in entry["generated"]
    assert main(["generate", spec, "-d", str(folder)]) == 0  # auto takes what is there
    shown = " ".join(capsys.readouterr().out.split())
    assert (
        "strategy: 119 states, symbolic (run on BDDs) (reused: newer than the specification)"
        in shown
    )
    assert main(["generate", spec, "-d", str(folder), "--strategy", "explicit"]) == 0
    assert "strategy: 95 states\n" in capsys.readouterr().out  # solved again, not reused
    assert _strategy_files(folder) == ["strategy.aut", "strategy.json"]


def test_an_unknown_strategy_kind_is_refused_with_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = str(ROOT / "specs" / "rescap" / "rescap.yaml")
    with pytest.raises(SystemExit) as exited:
        main(["generate", spec, "-d", str(tmp_path / "dep"), "--strategy", "bdd"])
    assert exited.value.code == 2
    assert "invalid choice: 'bdd'" in capsys.readouterr().err
    assert not (tmp_path / "dep").exists()
