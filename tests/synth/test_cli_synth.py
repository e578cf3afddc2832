"""``fprimepy synth`` end to end: real files, the real solver, the real verifier and writers."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.formats import read_automaton
from tests.synth.synth_helpers import CORPUS

GRID = CORPUS / "grid_4x4_k2.slugsin"
UNREAL = CORPUS / "grid_4x4_k2_unreal.slugsin"


@pytest.mark.usefixtures("corpus")
def test_realizable_slugsin_exits_0_and_reports(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", "--slugsin", str(GRID), "--no-verify"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("grid_4x4_k2: realizable (standard semantics, dd.cudd)\n")
    assert "strategy: " in out and " states, 1 initial" in out


@pytest.mark.usefixtures("corpus")
def test_realizability_only_extracts_no_strategy(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", "--json", str(CORPUS / "grid_4x4_k2.json"), "--realizability-only"]) == 0
    assert "strategy:" not in capsys.readouterr().out


@pytest.mark.usefixtures("corpus")
def test_unrealizable_exits_3(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", "--slugsin", str(UNREAL)]) == 3
    assert "grid_4x4_k2_unreal: unrealizable" in capsys.readouterr().out


@pytest.mark.usefixtures("corpus")
def test_strategy_is_verified_and_written(tmp_path: Path) -> None:
    out = tmp_path / "grid.aut"
    assert main(["synth", str(GRID), "-o", str(out)]) == 0
    aut = read_automaton(out, env_vars=("blocked_0", "blocked_1"))
    assert 0 < len(aut) < 193


@pytest.mark.usefixtures("corpus")
def test_format_option_overrides_the_suffix(tmp_path: Path) -> None:
    out = tmp_path / "grid.txt"
    args = ["synth", "--slugsin", str(GRID), "--no-verify", "-o", str(out), "--format", "dot"]
    assert main(args) == 0
    assert out.read_text().lstrip().startswith("digraph")


@pytest.mark.usefixtures("corpus")
def test_autoref_backend_and_robotics_semantics(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["synth", "--slugsin", str(GRID), "--backend", "autoref", "--semantics", "robotics"]
    assert main([*args, "--realizability-only"]) == 0
    assert "(robotics semantics, dd.autoref)" in capsys.readouterr().out


def test_missing_spec_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["synth", str(tmp_path / "nope.spec")]) == 2
    assert "no such specification file" in capsys.readouterr().err


def test_bad_slugsin_exits_2_with_the_place(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.slugsin"
    bad.write_text("[INPUT]\nenemy\n[SYS_LIVENESS]\nenemi\n")
    out = tmp_path / "never.aut"
    assert main(["synth", "--slugsin", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4:1: unknown variable 'enemi'; did you mean 'enemy'?" in err
    assert not out.exists()


@pytest.mark.usefixtures("corpus")
def test_two_specs_are_bad_input() -> None:
    assert main(["synth", str(GRID), str(UNREAL)]) == 2


def test_no_spec_is_bad_input() -> None:
    assert main(["synth"]) == 2


@pytest.mark.usefixtures("corpus")
def test_explain_of_a_realizable_spec_has_nothing_to_replay() -> None:
    assert main(["synth", "explain", str(GRID)]) == 0


@pytest.mark.usefixtures("corpus")
def test_explicit_strategy_past_max_states_exits_1_and_suggests_symbolic(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "grid.aut"
    assert main(["synth", "--slugsin", str(GRID), "--max-states", "5", "-o", str(out)]) == 1
    assert "more than 5 states: keep it symbolic with --symbolic FILE" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.usefixtures("corpus")
def test_symbolic_writes_a_verified_strategy_that_verify_accepts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dump = tmp_path / "grid.bdd.json"
    args = ["synth", "--slugsin", str(GRID), "--max-states", "5", "--symbolic", str(dump)]
    assert main(args) == 0  # nothing enumerated: the explicit budget does not apply
    out = capsys.readouterr().out
    assert "symbolic strategy: 111 states, 418 transitions" in out
    assert (
        "OK: the strategy satisfies the specification (111 reachable of 111 states, 418 transitions"
        in out
    )
    assert f"symbolic strategy written to {dump}" in out
    assert main(["verify", "--slugsin", str(GRID), str(dump)]) == 0
    assert "OK: the strategy satisfies the specification" in capsys.readouterr().out
