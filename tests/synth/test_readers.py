"""Reading games: slugs's ``.slugsin`` format and the corpus's JSON format."""

from __future__ import annotations

from pathlib import Path

import pytest
from synth_helpers import CORPUS

from fprimepy.errors import InputError
from fprimepy.logic import And, Iff, Implies, Next, Not, Or, Var
from fprimepy.synth import (
    build_symbolic,
    parse_game_json,
    parse_infix,
    parse_slugsin,
    read_game_json,
    read_slugsin,
)

SMALL = """\
# a comment
[INPUT]
door

[OUTPUT]
in_b
lamp

[ENV_INIT]
! door

[SYS_INIT]
& ! in_b ! lamp

[SYS_TRANS]
| ! & ! in_b in_b' door'
^ lamp lamp'

[ENV_LIVENESS]
door

[SYS_LIVENESS]
in_b
! in_b
"""


def test_slugsin_sections_become_the_six_parts() -> None:
    game = parse_slugsin(SMALL, "small.slugsin")
    assert game.env_vars == ("door",)
    assert game.sys_vars == ("in_b", "lamp")
    assert len(game.sys_safety) == 2 and len(game.sys_liveness) == 2
    assert game.env_safety == ()
    assert game.sys_liveness[1].formula == Not(Var("in_b"))
    assert game.name == "small"


def test_slugsin_conjunct_remembers_its_line() -> None:
    origin = parse_slugsin(SMALL, "small.slugsin").sys_safety[1].origin
    assert (origin.kind, origin.file, origin.line, origin.text) == (
        "input",
        "small.slugsin",
        17,
        "^ lamp lamp'",
    )


def test_slugsin_prime_is_next_and_caret_is_xor() -> None:
    formula = parse_slugsin(SMALL).sys_safety[1].formula
    assert formula == Not(Iff(Var("lamp"), Next(Var("lamp"))))


def test_slugsin_memoisation_refers_to_earlier_buffer_entries() -> None:
    text = "[INPUT]\na\nb\n[OUTPUT]\nc\n[SYS_TRANS]\n$ 3 & a b | ?0 c & ?1 ?0\n"
    formula = parse_slugsin(text).sys_safety[0].formula
    ab = And((Var("a"), Var("b")))
    assert formula == And((Or((ab, Var("c"))), ab))


def test_slugsin_unknown_variable_suggests_closest_name() -> None:
    text = "[INPUT]\nenemy\n[OUTPUT]\nattack\n[SYS_TRANS]\n| ! enemi attack'\n"
    with pytest.raises(InputError) as info:
        parse_slugsin(text, "spec.slugsin")
    assert str(info.value) == "spec.slugsin:6:5: unknown variable 'enemi'; did you mean 'enemy'?"
    assert info.value.context().endswith("| ! enemi attack'\n    ^")


def test_slugsin_unknown_section_is_an_input_error() -> None:
    with pytest.raises(InputError, match="did you mean '\\[SYS_TRANS\\]'"):
        parse_slugsin("[INPUT]\na\n[SYS_TRNS]\na\n")


def test_slugsin_missing_operand_is_an_input_error() -> None:
    with pytest.raises(InputError, match="ends too early"):
        parse_slugsin("[INPUT]\na\n[SYS_LIVENESS]\n& a\n")


def test_slugsin_extra_tokens_are_an_input_error() -> None:
    with pytest.raises(InputError, match="extra text"):
        parse_slugsin("[INPUT]\na\n[SYS_LIVENESS]\na a\n")


def test_env_safety_may_not_read_the_systems_next_value() -> None:
    with pytest.raises(InputError, match="system's next value y'"):
        parse_slugsin("[INPUT]\nx\n[OUTPUT]\ny\n[ENV_TRANS]\n| x y'\n")


def test_init_may_not_use_next_values() -> None:
    with pytest.raises(InputError, match="next value"):
        parse_slugsin("[INPUT]\nx\n[ENV_INIT]\nx'\n")


def test_infix_precedence_not_and_or_implies_iff() -> None:
    a, b, c = Var("a"), Var("b"), Var("c")
    f = parse_infix("!a & b | c -> a <-> b", {"a", "b", "c"})
    assert f == Iff(Implies(Or((And((Not(a), b)), c)), a), b)


def test_infix_implication_is_right_associative_and_next_works() -> None:
    a, b = Var("a"), Var("b")
    f = parse_infix("a -> b -> next(a)", {"a", "b"})
    assert f == Implies(a, Implies(b, Next(a)))


def test_infix_unknown_variable_suggests_closest_name() -> None:
    with pytest.raises(InputError, match="did you mean 'blocked_0'"):
        parse_infix("blocked_O'", {"blocked_0", "x"})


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


def test_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read"):
        read_slugsin(tmp_path / "nope.slugsin")


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("name", ["grid_4x4_k2", "amba_ahb_realizable_amba_ahb_1"])
def test_slugsin_and_json_of_a_corpus_game_give_the_same_bdds(name: str) -> None:
    a = build_symbolic(read_slugsin(CORPUS / f"{name}.slugsin"), "cudd")
    b = build_symbolic(read_game_json(CORPUS / f"{name}.json"), a.backend)
    for part in ("env_init", "sys_init", "env_trans", "sys_trans"):
        assert getattr(a, part) == getattr(b, part), part
    assert a.sys_goals == b.sys_goals and a.env_goals == b.env_goals
