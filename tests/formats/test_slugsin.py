"""slugs's ``.slugsin`` format: reading, writing, and reading what was written."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.errors import InputError, Location
from fprimepy.formats.slugsin import (
    game_to_slugsin,
    parse_slugsin,
    prefix,
    read_slugsin,
    write_slugsin,
)
from fprimepy.logic.formula import FALSE, TRUE, And, Formula, Iff, Implies, Next, Not, Or, Var, conj
from fprimepy.logic.game import PARTS, Conjunct, GR1Game
from tests.formats.games import same_game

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


def test_slugsin_memoisation_blocks_nest() -> None:
    text = "[INPUT]\na\nb\n[SYS_TRANS]\n$ 2 ! a & ?0 $ 2 b | ?0 ?0\n"
    formula = parse_slugsin(text).sys_safety[0].formula
    assert formula == And((Not(Var("a")), Or((Var("b"), Var("b")))))


def test_slugsin_reference_outside_a_block_is_an_input_error() -> None:
    with pytest.raises(InputError, match="refers to no earlier formula"):
        parse_slugsin("[INPUT]\na\n[SYS_TRANS]\n& a ?0\n")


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


def test_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read"):
        read_slugsin(tmp_path / "nope.slugsin")


def test_prefix_notation_of_each_operator() -> None:
    a, b = Var("a"), Var("b")
    assert prefix(And((a, Not(b), Next(a)))) == "& a & ! b a'"
    assert prefix(Or((a, b))) == "| a b"
    assert prefix(Implies(a, Next(b))) == "| ! a b'"
    assert prefix(Iff(a, b)) == "! ^ a b"
    assert prefix(Not(Iff(a, b))) == "^ a b"
    assert prefix(Next(And((a, b)))) == "& a' b'"
    assert prefix(conj([])) == "1"


# --------------------------------------------------------------------------- round trips


def _small_game() -> GR1Game:
    """A game in the reader's own shapes: binary ``&``/``|``, xor as ``!(x <-> y)``."""
    door, lamp, in_b = Var("door"), Var("lamp"), Var("in_b")

    def part(*formulas: Formula) -> tuple[Conjunct, ...]:
        return tuple(Conjunct(f) for f in formulas)

    return GR1Game(
        env_vars=("door",),
        sys_vars=("in_b", "lamp"),
        env_init=part(Not(door)),
        sys_init=part(And((Not(in_b), Not(lamp))), TRUE),
        env_safety=part(Or((door, Not(Next(door))))),
        sys_safety=part(
            Or((Not(And((Not(in_b), Next(in_b)))), Next(door))),
            Not(Iff(lamp, Next(lamp))),
            And((Next(lamp), Or((FALSE, Next(in_b))))),
        ),
        env_liveness=part(door),
        sys_liveness=part(in_b, Not(in_b)),
        name="small",
    )


def test_a_small_game_reads_back_as_written() -> None:
    game = _small_game()
    same_game(parse_slugsin(game_to_slugsin(game), "small.slugsin"), game)


def test_what_is_written_reads_back_from_a_file(tmp_path: Path) -> None:
    game = _small_game()
    path = write_slugsin(game, tmp_path / "small.slugsin")
    same_game(read_slugsin(path), game)


def test_other_shapes_are_written_as_equivalent_formulas() -> None:
    a, b, c = Var("a"), Var("b"), Var("c")
    game = GR1Game(
        env_vars=("a", "b"),
        sys_vars=("c",),
        sys_safety=(
            Conjunct(And((a, b, Next(c)))),
            Conjunct(Implies(a, Next(c))),
            Conjunct(Iff(b, Next(And((a, c))))),
        ),
    )
    back = parse_slugsin(game_to_slugsin(game))
    assert [c.formula for c in back.sys_safety] == [
        And((a, b, Next(c))),
        Or((Not(a), Next(c))),
        Not(Not(Iff(b, And((Next(a), Next(c)))))),
    ]


@pytest.mark.parametrize(
    "name", ["grid_4x4_k2", "amba_ahb_realizable_amba_ahb_1", "gen_buf_realizable_5_genbuf"]
)
def test_a_corpus_game_reads_back_as_written(corpus: Path, name: str) -> None:
    game = read_slugsin(corpus / "gr1" / f"{name}.slugsin")
    again = parse_slugsin(game_to_slugsin(game), f"{name}.slugsin")
    same_game(again, game)
    assert sum(len(again.part(p)) for p in PARTS) > 0


# --------------------------------------------------------------------------- deep input


def test_a_formula_nested_5000_deep_is_refused_and_a_chain_of_5000_is_flat() -> None:
    deep = "! " * 5000 + "a"
    with pytest.raises(InputError, match="nested 5000 levels deep: at most 100") as info:
        parse_slugsin(f"[INPUT]\na\n[SYS_LIVENESS]\n{deep}\n", "deep.slugsin")
    assert info.value.location == Location("deep.slugsin", 4, 1)
    game = parse_slugsin("[INPUT]\na\n[SYS_LIVENESS]\n& a " + "& a " * 4999 + "a\n")
    chain = game.sys_liveness[0].formula
    assert chain == And((Var("a"),) * 5001)
    text = game_to_slugsin(game)
    assert parse_slugsin(text).sys_liveness[0].formula == chain
    # a chain nested to the left is flat too, and a shared ($) subformula stays shared
    left = parse_slugsin("[INPUT]\na\nb\n[SYS_LIVENESS]\n" + "| " * 3000 + "a" + " b" * 3000)
    assert left.sys_liveness[0].formula == Or((Var("a"),) + (Var("b"),) * 3000)
    [shared] = parse_slugsin("[INPUT]\na\nb\n[ENV_TRANS]\n$ 2 & a b & ?0 & ?0 a\n").env_safety
    ab = And((Var("a"), Var("b")))
    assert shared.formula == And((ab, ab, Var("a")))
    assert isinstance(shared.formula, And)
    assert shared.formula.args[0] is shared.formula.args[1]
