"""The JSON game format: reading, writing, and reading what was written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.formats.json_game import (
    game_to_json,
    parse_game_json,
    read_game_json,
    write_game_json,
)
from fprimepy.formats.slugsin import read_slugsin
from fprimepy.logic.formula import FALSE, TRUE, And, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.game import Conjunct, GR1Game, RegionEncoding
from fprimepy.synth import build_symbolic
from tests.formats.games import same_game


def test_json_game_formula_remembers_its_line(tmp_path: Path) -> None:
    raw = (
        '{"env_vars": ["x"], "sys_vars": ["y"],\n'
        ' "env_init": "!x",\n'
        ' "sys_safety": ["y\' <-> x\'"],\n'
        ' "sys_liveness": ["y"]}\n'
    )
    path = tmp_path / "g.json"
    path.write_text(raw)
    game = read_game_json(path)
    assert game.sys_safety[0].origin.line == 3
    assert game.sys_safety[0].formula == Iff(Next(Var("y")), Next(Var("x")))
    assert game.name == "g"


def test_json_game_that_is_not_json_is_an_input_error() -> None:
    with pytest.raises(InputError, match="not JSON"):
        parse_game_json("{", "bad.json")


def test_a_formula_error_names_line_and_column_in_the_json_file() -> None:
    raw = '{"env_vars": ["x"], "sys_vars": ["y"],\n "sys_safety": ["y\' -> x | z"]}\n'
    with pytest.raises(InputError) as info:
        parse_game_json(raw, "g.json")
    assert str(info.value) == "g.json:2:28: unknown variable 'z'"
    assert info.value.context().endswith('["y\' -> x | z"]}\n' + " " * 27 + "^")


def test_a_temporal_operator_is_not_part_of_a_json_game_formula() -> None:
    raw = '{"env_vars": ["x"], "sys_vars": [], "env_liveness": ["[]<>x"]}'
    with pytest.raises(InputError, match="no temporal operator"):
        parse_game_json(raw, "g.json")


def test_init_may_be_a_list_and_xor_is_read() -> None:
    raw = '{"env_vars": ["x"], "sys_vars": ["y"], "sys_init": ["x ^ y", "y"]}'
    game = parse_game_json(raw)
    assert [c.formula for c in game.sys_init] == [Not(Iff(Var("x"), Var("y"))), Var("y")]


# --------------------------------------------------------------------------- round trips


def _small_game() -> GR1Game:
    x, y, z = Var("x"), Var("y"), Var("z")
    return GR1Game(
        env_vars=("x",),
        sys_vars=("y", "z"),
        env_init=(Conjunct(Not(x)),),
        sys_init=(Conjunct(And((Not(y), z))), Conjunct(Or((y, FALSE)))),
        env_safety=(Conjunct(Implies(x, Not(Next(x)))),),
        sys_safety=(
            Conjunct(Iff(Next(y), Next(x))),
            Conjunct(Implies(And((y, z)), Implies(Next(z), Not(Iff(Next(y), z))))),
            Conjunct(Or((And((x, Next(y))), And((Not(x), TRUE))))),
        ),
        env_liveness=(Conjunct(x),),
        sys_liveness=(Conjunct(y), Conjunct(Iff(Iff(y, z), x))),
        region_encoding=RegionEncoding(("r1", "r2"), ("z",), "onehot"),
        name="small",
    )


def test_a_small_game_reads_back_as_written() -> None:
    game = _small_game()
    back = parse_game_json(json.dumps(game_to_json(game, "robotics")), "small.json")
    same_game(back, game, init_as_one=True)


def test_what_is_written_reads_back_from_a_file(tmp_path: Path) -> None:
    game = _small_game()
    path = write_game_json(game, tmp_path / "small.json", "robotics")
    assert json.loads(path.read_text())["semantics"] == {"initial": "robotics"}
    same_game(read_game_json(path), game, init_as_one=True)


@pytest.mark.parametrize(
    "name", ["grid_4x4_k2", "amba_ahb_realizable_amba_ahb_1", "gen_buf_realizable_5_genbuf"]
)
def test_a_corpus_game_reads_back_as_written(corpus: Path, name: str) -> None:
    game = read_game_json(corpus / "gr1" / f"{name}.json")
    again = parse_game_json(json.dumps(game_to_json(game)), f"{name}.json")
    same_game(again, game, init_as_one=True)


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("name", ["grid_4x4_k2", "amba_ahb_realizable_amba_ahb_1"])
def test_slugsin_and_json_of_a_corpus_game_give_the_same_bdds(corpus: Path, name: str) -> None:
    a = build_symbolic(read_slugsin(corpus / "gr1" / f"{name}.slugsin"), "cudd")
    b = build_symbolic(read_game_json(corpus / "gr1" / f"{name}.json"), a.backend)
    for part in ("env_init", "sys_init", "env_trans", "sys_trans"):
        assert getattr(a, part) == getattr(b, part), part
    assert a.sys_goals == b.sys_goals and a.env_goals == b.env_goals


# --------------------------------------------------------------------------- deep input


def test_a_formula_nested_5000_deep_is_refused_without_recursion() -> None:
    deep = "!(" * 5000 + "x" + ")" * 5000
    with pytest.raises(InputError, match="nested 5000 levels deep: at most 100"):
        parse_game_json(json.dumps({"env_vars": ["x"], "sys_vars": [], "env_init": deep}))
    deep = "!(" * 100 + "x" + ")" * 100
    game = parse_game_json(json.dumps({"env_vars": ["x"], "sys_vars": [], "env_init": deep}))
    f = game.env_init[0].formula
    depth = 0
    while isinstance(f, Not):
        f, depth = f.arg, depth + 1
    assert (depth, f) == (100, Var("x"))


def test_json_nested_too_deeply_is_an_input_error() -> None:
    with pytest.raises(InputError, match="nested too deeply") as info:
        parse_game_json("[" * 100_000 + "]" * 100_000, "deep.json")
    assert info.value.location is not None and info.value.location.file == "deep.json"
