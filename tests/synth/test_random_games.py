"""Random tiny games: the BDD solver against an explicit-state solver written without BDDs.

The explicit solver enumerates every state and transition and evaluates the formulas directly
(``fprimepy.logic.formula.evaluate``), so a quantifier or priming mistake in the BDD code shows up
as a different winning set. Realizable games' strategies also go through the explicit checker.
"""

from __future__ import annotations

import itertools
import random

import pytest

from fprimepy.logic import (
    TRUE,
    And,
    Conjunct,
    Formula,
    GR1Game,
    Iff,
    Next,
    Not,
    Or,
    Origin,
    Var,
)
from fprimepy.logic.formula import evaluate
from fprimepy.synth import Semantics, solve
from tests.synth.synth_helpers import Checker

State = tuple[bool, ...]


def random_formula(
    rng: random.Random, names: list[str], next_names: list[str], depth: int
) -> Formula:
    if depth == 0 or rng.random() < 0.25:
        pool: list[Formula] = [Var(n) for n in names]
        pool += [Next(Var(n)) for n in next_names]
        leaf = rng.choice(pool) if pool else TRUE
        return Not(leaf) if rng.random() < 0.4 else leaf
    kind = rng.randrange(4)
    a = random_formula(rng, names, next_names, depth - 1)
    b = random_formula(rng, names, next_names, depth - 1)
    if kind == 0:
        return And((a, b))
    if kind == 1:
        return Or((a, b))
    if kind == 2:
        return Iff(a, b)
    return Not(a)


def random_game(seed: int) -> GR1Game:
    rng = random.Random(seed)
    env = ["e0", "e1"][: rng.randint(1, 2)]
    sys = ["s0", "s1"][: rng.randint(1, 2)]
    every = env + sys

    def conjuncts(n: int, names: list[str], nexts: list[str], depth: int) -> tuple[Conjunct, ...]:
        return tuple(
            Conjunct(random_formula(rng, names, nexts, depth), Origin(kind="input"))
            for _ in range(n)
        )

    return GR1Game(
        env_vars=tuple(env),
        sys_vars=tuple(sys),
        env_init=conjuncts(rng.randint(0, 1), env, [], 1),
        sys_init=conjuncts(rng.randint(0, 1), every, [], 1),
        env_safety=conjuncts(rng.randint(0, 1), every, env, 2),
        sys_safety=conjuncts(rng.randint(0, 2), every, every, 2),
        env_liveness=conjuncts(rng.randint(0, 2), every, [], 1),
        sys_liveness=conjuncts(rng.randint(1, 3), every, [], 1),
        name=f"random_{seed}",
    )


def explicit_winning(game: GR1Game) -> set[State]:
    """The three-nested fixpoint on explicit sets of states (goals read in the next state)."""
    names = game.env_vars + game.sys_vars
    n_env = len(game.env_vars)
    states = list(itertools.product((False, True), repeat=len(names)))
    val = {s: dict(zip(names, s, strict=True)) for s in states}
    env_t, sys_t = game.formula("env_safety"), game.formula("sys_safety")
    env_moves = {
        s: [
            x
            for x in itertools.product((False, True), repeat=n_env)
            if evaluate(env_t, val[s], dict(zip(names, x + s[n_env:], strict=True)))
        ]
        for s in states
    }
    succ = {
        (s, x): [t for t in states if t[:n_env] == x and evaluate(sys_t, val[s], val[t])]
        for s in states
        for x in env_moves[s]
    }
    goals = [c.formula for c in game.sys_liveness] or [TRUE]
    assumptions = [c.formula for c in game.env_liveness] or [TRUE]

    def cpre(target: set[State]) -> set[State]:
        # \A x' . env_safety -> \E y' . sys_safety & target'
        return {
            s for s in states if all(any(t in target for t in succ[(s, x)]) for x in env_moves[s])
        }

    z = set(states)
    while True:
        new_z = set(states)
        for goal in goals:
            reach = {t for t in z if evaluate(goal, val[t])}
            y: set[State] = set()
            while True:
                new_y: set[State] = set()
                for a in assumptions:
                    not_a = {t for t in states if not evaluate(a, val[t])}
                    x = set(states)
                    while True:
                        new_x = cpre(reach | y | (not_a & x))
                        if new_x == x:
                            break
                        x = new_x
                    new_y |= x
                if new_y == y:
                    break
                y = new_y
            new_z &= y
        if new_z == z:
            return z
        z = new_z


def explicit_realizable(game: GR1Game, winning: set[State], semantics: str) -> bool:
    names = game.env_vars + game.sys_vars
    n_env = len(game.env_vars)
    env_i, sys_i = game.formula("env_init"), game.formula("sys_init")
    states = list(itertools.product((False, True), repeat=len(names)))
    val = {s: dict(zip(names, s, strict=True)) for s in states}
    if semantics == "robotics":
        return all(
            s in winning for s in states if evaluate(env_i, val[s]) and evaluate(sys_i, val[s])
        )
    for x in itertools.product((False, True), repeat=n_env):
        group = [s for s in states if s[:n_env] == x]
        if any(evaluate(env_i, val[s]) for s in group) and not any(
            evaluate(sys_i, val[s]) and s in winning for s in group
        ):
            return False
    return True


SEEDS = range(60)


@pytest.mark.parametrize("seed", SEEDS)
def test_bdd_solver_agrees_with_explicit_solver(seed: int, check_strategy: Checker) -> None:
    game = random_game(seed)
    winning = explicit_winning(game)
    semantics: Semantics
    for semantics in ("standard", "robotics"):
        solution = solve(game, semantics=semantics)
        g = solution.symbolic
        names = g.unprimed
        bdd_winning = {
            tuple(a[v] for v in names)
            for a in g.bdd.pick_iter(solution.winning, care_vars=set(names))
        }
        assert bdd_winning == winning
        assert solution.realizable == explicit_realizable(game, winning, semantics)
        if solution.realizable:
            check_strategy(game, solution.strategy(), semantics)


def test_random_games_cover_both_verdicts() -> None:
    verdicts = {
        explicit_realizable(g, explicit_winning(g), "standard")
        for g in (random_game(s) for s in SEEDS)
    }
    assert verdicts == {True, False}
