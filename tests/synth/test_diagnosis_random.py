"""Random small games: the counterstrategy wins exactly where the solver says the system loses,
and its explicit automaton wins every play; the verifier accepts every strategy the solver
extracts."""

from __future__ import annotations

import itertools
import random
from dataclasses import replace

import networkx as nx
import pytest

from fprimepy.logic import (
    And,
    Automaton,
    Conjunct,
    Formula,
    GR1Game,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
)
from fprimepy.logic.formula import evaluate, variables
from fprimepy.synth import solve
from fprimepy.synth.diagnosis import compute_counterstrategy, counterstrategy, diagnose
from fprimepy.synth.diagnosis.selection import Selection
from fprimepy.synth.fixpoint import solve_fixpoint
from fprimepy.verify import verify

ENV = ("a", "b")
SYS = ("p", "q")


def random_formula(rng: random.Random, names: list[tuple[str, bool]], depth: int) -> Formula:
    if depth == 0 or rng.random() < 0.3:
        name, primed = rng.choice(names)
        atom: Formula = Next(Var(name)) if primed else Var(name)
        return Not(atom) if rng.random() < 0.5 else atom
    left = random_formula(rng, names, depth - 1)
    right = random_formula(rng, names, depth - 1)
    match rng.randrange(4):
        case 0:
            return And((left, right))
        case 1:
            return Or((left, right))
        case 2:
            return Implies(left, right)
        case _:
            return Iff(left, right)


def random_game(seed: int) -> GR1Game:
    rng = random.Random(seed)
    now = [(v, False) for v in ENV + SYS]
    env_moves = now + [(v, True) for v in ENV]
    all_moves = env_moves + [(v, True) for v in SYS]

    def some(names: list[tuple[str, bool]], most: int) -> tuple[Conjunct, ...]:
        return tuple(Conjunct(random_formula(rng, names, 2)) for _ in range(rng.randint(0, most)))

    return GR1Game(
        env_vars=ENV,
        sys_vars=SYS,
        env_init=some([(v, False) for v in ENV], 1),
        sys_init=some(now, 1),
        env_safety=some(env_moves, 1),
        sys_safety=some(all_moves, 2),
        env_liveness=some(now, 2),
        sys_liveness=some(now, 2),
        name=f"random{seed}",
    )


def transition_holds(f: Formula, cur: dict[str, bool], nxt: dict[str, bool]) -> bool:
    return evaluate(f, cur, nxt)


def goal_holds(f: Formula, cur: dict[str, bool], nxt: dict[str, bool]) -> bool:
    # the solver reads a goal without next in the next state
    return evaluate(f, nxt, nxt) if not _has_next(f) else evaluate(f, cur, nxt)


def _has_next(f: Formula) -> bool:
    return any(primed for _, primed in variables(f))


def assert_counterstrategy_wins(game: GR1Game, aut: Automaton) -> None:
    values = {s: {**st.inputs, **st.outputs} for s, st in aut.states.items()}
    env_safety = [c.formula for c in game.env_safety]
    sys_safety = [c.formula for c in game.sys_safety]
    graph = nx.DiGraph()
    graph.add_nodes_from(aut.states)
    for s, st in aut.states.items():
        cur = values[s]
        for t in st.successors:
            assert all(transition_holds(f, cur, values[t]) for f in env_safety)
            assert all(transition_holds(f, cur, values[t]) for f in sys_safety)
            graph.add_edge(s, t)
        # the environment makes one move; the successors are all legal system answers
        env_next = {tuple(values[t][v] for v in ENV) for t in st.successors}
        assert len(env_next) <= 1
        if st.successors:
            x = dict(zip(ENV, next(iter(env_next)), strict=True))
            legal = sum(
                all(
                    transition_holds(f, cur, x | dict(zip(SYS, ys, strict=True)))
                    for f in sys_safety
                )
                for ys in itertools.product((False, True), repeat=len(SYS))
            )
            assert legal == len(st.successors)
    sys_goals = [c.formula for c in game.sys_liveness]
    env_goals = [c.formula for c in game.env_liveness]
    for component in nx.strongly_connected_components(graph):
        inner = [(s, t) for s, t in graph.edges if s in component and t in component]
        if not inner:
            continue
        # some system goal never holds inside the cycle (without goals, no cycle may exist)
        assert any(
            not any(goal_holds(g, values[s], values[t]) for s, t in inner) for g in sys_goals
        ), f"a cycle lets every system goal recur: {component}"
        # every cycle meets every environment goal
        for g in env_goals:
            rest = nx.DiGraph([(s, t) for s, t in inner if not goal_holds(g, values[s], values[t])])
            assert nx.is_directed_acyclic_graph(rest), f"a cycle avoids the assumption {g}"


SEEDS = range(60)


@pytest.mark.parametrize("semantics", ["standard", "robotics"])
def test_counterstrategy_is_the_complement_of_the_winning_set(semantics: str) -> None:
    for seed in SEEDS:
        game = random_game(seed)
        sel = Selection(game)
        cs = compute_counterstrategy(sel.full, semantics)  # type: ignore[arg-type]
        z = solve_fixpoint(sel.full, early_exit=False).z
        assert cs.winning == ~z, game.name
        realizable = solve(game, semantics=semantics).realizable  # type: ignore[arg-type]
        env_wins = bool(cs.initial_states()) or cs.initial_deadlock() is not None
        assert env_wins == (not realizable), game.name


@pytest.mark.parametrize("semantics", ["standard", "robotics"])
def test_random_strategies_verify_and_counterstrategies_win(semantics: str) -> None:
    kinds = set()
    for seed in SEEDS:
        game = random_game(seed)
        solution = solve(game, semantics=semantics)  # type: ignore[arg-type]
        if solution.realizable:
            report = verify(game, solution.strategy(), semantics=semantics)  # type: ignore[arg-type]
            assert report.ok, f"{game.name}: {report}"
        else:
            assert_counterstrategy_wins(game, counterstrategy(game, semantics=semantics))  # type: ignore[arg-type]
            d = diagnose(game, semantics=semantics, core=False)  # type: ignore[arg-type]
            assert d.agent == "system"
            kinds.add(d.cause)
    assert len(kinds) >= 3  # the seeds exercise several causes


def keep_only(game: GR1Game, core: tuple[Conjunct, ...]) -> GR1Game:
    """``game`` with the system's sentences cut down to ``core`` (assumptions kept)."""

    def part(conjuncts: tuple[Conjunct, ...]) -> tuple[Conjunct, ...]:
        return tuple(c for c in conjuncts if any(c is k for k in core))

    return replace(
        game,
        sys_init=part(game.sys_init),
        sys_safety=part(game.sys_safety),
        sys_liveness=part(game.sys_liveness),
    )


def test_unrealizable_cores_are_minimal_for_the_solver() -> None:
    checked = 0
    for seed in SEEDS:
        game = random_game(seed)
        if solve(game, semantics="robotics").realizable:
            continue
        d = diagnose(game, semantics="robotics")
        if d.cause not in ("deadlock", "livelock"):
            continue
        assert not solve(keep_only(game, d.core), semantics="robotics").realizable
        for dropped in d.core:
            smaller = tuple(c for c in d.core if c is not dropped)
            assert solve(keep_only(game, smaller), semantics="robotics").realizable, game.name
        checked += 1
    assert checked >= 10
