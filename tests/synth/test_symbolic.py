"""The symbolic game: variable order, priming, and how each part becomes a BDD."""

from __future__ import annotations

import pytest

from fprimepy.errors import InputError
from fprimepy.logic import And, Conjunct, GR1Game, Next, Not, Or, Var
from fprimepy.synth import build_symbolic, open_backend, read_slugsin, solve
from fprimepy.synth.symbolic import FormulaBuilder
from tests.synth.synth_helpers import CORPUS, make_game


def test_a_state_guarantee_over_system_variables_is_read_in_the_state_entered() -> None:
    g = build_symbolic(make_game("e", "a", sys_liveness=("a",), env_liveness=("!e",)))
    assert g.sys_goals == (g.bdd.var("a'"),)


def test_a_state_guarantee_reading_the_environment_is_read_in_the_state_left() -> None:
    g = build_symbolic(make_game("e", "a", sys_liveness=("a | e",)))
    assert g.sys_goals == (g.bdd.var("a") | g.bdd.var("e"),)


def test_a_state_assumption_over_environment_variables_is_read_in_the_state_entered() -> None:
    g = build_symbolic(make_game("e", "a", sys_liveness=("a",), env_liveness=("!e",)))
    assert g.env_goals == (~g.bdd.var("e'"),)


def test_a_state_assumption_reading_the_system_is_read_in_the_state_left() -> None:
    g = build_symbolic(make_game("e", "a", sys_liveness=("a",), env_liveness=("!e | a",)))
    assert g.env_goals == (~g.bdd.var("e") | g.bdd.var("a"),)


def test_goal_with_a_next_value_stays_a_transition_formula() -> None:
    g = build_symbolic(make_game("", "a", sys_liveness=("!a & a'",)))
    assert g.sys_goals == (~g.bdd.var("a") & g.bdd.var("a'"),)


def test_empty_liveness_is_one_true_goal_and_assumption() -> None:
    g = build_symbolic(make_game("e", "a"))
    assert g.sys_goals == (g.bdd.true,) and g.env_goals == (g.bdd.true,)


def test_variables_sit_next_to_their_primed_copies_env_first() -> None:
    g = build_symbolic(make_game("e f", "a b"), reorder=False)
    levels = [g.bdd.level_of_var(v) for v in ("e", "e'", "f", "f'", "a", "a'", "b", "b'")]
    assert levels == list(range(8))


@pytest.mark.usefixtures("corpus")
def test_reordering_keeps_each_pair_together() -> None:
    solution = solve(read_slugsin(CORPUS / "gen_buf_realizable_5_genbuf.slugsin"))
    g = solution.symbolic
    for name in g.unprimed:
        assert abs(g.bdd.level_of_var(name) - g.bdd.level_of_var(f"{name}'")) == 1


def test_prime_and_unprime_are_inverse() -> None:
    g = build_symbolic(make_game("e", "a"))
    u = g.bdd.var("e") & ~g.bdd.var("a")
    assert g.prime(u) == g.bdd.var("e'") & ~g.bdd.var("a'")
    assert g.unprime(g.prime(u)) == u


def test_primed_name_mapping_is_public() -> None:
    g = build_symbolic(make_game("e", "a"))
    assert g.primes == {"e": "e'", "a": "a'"}
    assert (g.env_primed, g.sys_primed) == (("e'",), ("a'",))


def test_nested_next_is_an_input_error() -> None:
    game = GR1Game(
        env_vars=(),
        sys_vars=("a",),
        sys_safety=(Conjunct(Next(Next(Var("a")))),),
    )
    with pytest.raises(InputError, match="next\\(next"):
        build_symbolic(game)


@pytest.mark.usefixtures("corpus")
def test_formula_of_a_part_is_its_transition_bdd() -> None:
    game = read_slugsin(CORPUS / "grid_8x8_k2.slugsin")
    g = build_symbolic(game)
    assert g.sys_trans == g.formula(game.formula("sys_safety"))


def test_a_shared_subformula_is_built_once() -> None:
    # slugs's "$ 2 & a b | ?0 ?0": one object used twice, as the reader produces it
    shared = And((Var("a"), Var("b")))
    builder = FormulaBuilder(open_backend("cudd"))
    builder.bdd.declare("a", "b")
    builder.build(Or((shared, Not(shared))))
    assert len(builder.memo) == 5  # a, b, a & b, !(a & b), the disjunction
