"""``fprimepy verify``: exit 0 for a correct strategy, 1 for a wrong one, 2 for bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.cli import main
from tests.shared import shared_path

SLUGSIN = """\
[INPUT]
fire

[OUTPUT]
alarm

[ENV_INIT]
! fire

[SYS_INIT]
! alarm

[SYS_TRANS]
| & alarm' fire' & ! alarm' ! fire'

[ENV_LIVENESS]
fire

[SYS_LIVENESS]
alarm
"""

GOOD = """\
State 0 with rank 0 -> <fire:0, alarm:0>
	With successors : 0, 1
State 1 with rank 0 -> <fire:1, alarm:1>
	With successors : 0, 1
"""


@pytest.fixture
def game(tmp_path: Path) -> Path:
    path = tmp_path / "alarm.slugsin"
    path.write_text(SLUGSIN)
    return path


def test_correct_strategy_exits_0(
    game: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    aut = tmp_path / "alarm.aut"
    aut.write_text(GOOD)
    assert main(["verify", "--slugsin", str(game), str(aut)]) == 0
    assert capsys.readouterr().out.startswith("OK: the strategy satisfies the specification")


def test_slugsin_as_spec_argument(game: Path, tmp_path: Path) -> None:
    aut = tmp_path / "alarm.aut"
    aut.write_text(GOOD)
    assert main(["verify", str(game), str(aut), "--semantics", "robotics"]) == 0


def test_wrong_strategy_exits_1_and_names_the_problem(
    game: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    aut = tmp_path / "bad.aut"
    aut.write_text(GOOD.replace("<fire:1, alarm:1>", "<fire:1, alarm:0>"))
    assert main(["verify", "--slugsin", str(game), str(aut)]) == 1
    out = capsys.readouterr().out
    assert "safety violation: transition 0 -> 1 violates the system's safety" in out
    assert "goal never reached: system goal 0 never holds" in out


def test_counterstrategy_is_bad_input(
    game: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    aut = tmp_path / "counter.aut"
    aut.write_text("State 0 with rank (0,-1) -> <fire:0, alarm:0>\n\tWith successors : 0\n")
    assert main(["verify", "--slugsin", str(game), str(aut)]) == 2
    assert "counterstrategy" in capsys.readouterr().err


def test_missing_files_are_bad_input(
    game: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["verify", "--slugsin", str(game), str(tmp_path / "none.aut")]) == 2
    assert "cannot read the strategy" in capsys.readouterr().err
    assert main(["verify", str(tmp_path / "none.slugsin"), str(tmp_path / "none.aut")]) == 2
    assert "no such specification file" in capsys.readouterr().err


def test_wrong_number_of_files_is_bad_input(game: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", str(game)]) == 2
    assert "give SPEC and STRATEGY" in capsys.readouterr().err


def test_automaton_without_the_game_variables_is_wrong(game: Path, tmp_path: Path) -> None:
    aut = tmp_path / "other.aut"
    aut.write_text("State 0 with rank 0 -> <smoke:0, alarm:0>\n\tWith successors : 0\n")
    assert main(["verify", "--slugsin", str(game), str(aut)]) == 1


FIREFIGHTING = shared_path("corpus/ltlmop/firefighting/firefighting.spec")


@pytest.mark.usefixtures("corpus")
def test_ltlmop_spec_and_solver_strategy(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fprimepy.formats import write_automaton
    from fprimepy.spec import compile_path
    from fprimepy.synth import solve

    game = compile_path(str(FIREFIGHTING)).game
    aut = solve(game, semantics="robotics").strategy()
    path = write_automaton(aut, tmp_path / "firefighting.aut")
    assert main(["verify", str(FIREFIGHTING), str(path), "--semantics", "robotics"]) == 0
    assert capsys.readouterr().out.startswith("OK: the strategy satisfies the specification")
    # without its last state's successors the strategy is wrong
    text = path.read_text().rstrip("\n").rsplit("\n", 1)[0] + "\n\tWith no successors.\n"
    path.write_text(text)
    assert main(["verify", str(FIREFIGHTING), str(path), "--semantics", "robotics"]) == 1
    assert "missing successor" in capsys.readouterr().out


def test_a_symbolic_strategy_is_verified_and_a_wrong_one_exits_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import dataclasses

    from fprimepy.formats import to_bdd_json
    from fprimepy.formats.slugsin import read_slugsin
    from fprimepy.synth import solve

    game_file = tmp_path / "alarm.slugsin"
    game_file.write_text(SLUGSIN)
    controller = solve(read_slugsin(game_file)).controller()
    good, wrong = tmp_path / "good.bdd.json", tmp_path / "wrong.bdd.json"
    good.write_text(to_bdd_json(controller))
    silent = ~controller.bdd.var("alarm'")  # never sounds the alarm: breaks safety and the goal
    wrong.write_text(to_bdd_json(dataclasses.replace(controller, moves=(silent,))))
    assert main(["verify", "--slugsin", str(game_file), str(good)]) == 0
    assert "OK: the strategy satisfies the specification" in capsys.readouterr().out
    assert main(["verify", "--slugsin", str(game_file), str(wrong)]) == 1
    out = capsys.readouterr().out
    assert out.startswith("WRONG: ")
    assert "safety violation: goal counter 0: the move " in out
