"""Helpers of the synthesis tests: tiny hand-written games and an independent strategy check.

The check does not use BDDs: it evaluates the game's formulas on the automaton's explicit states
(``fprimepy.logic.formula.evaluate``) and looks for fair cycles with networkx.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import networkx as nx

from fprimepy.logic import Automaton, Conjunct, Formula, GR1Game, Origin
from fprimepy.logic.formula import evaluate, variables
from fprimepy.synth import parse_infix
from tests.shared import shared_path

CORPUS = shared_path("corpus/gr1")

Checker = Callable[[GR1Game, Automaton, str], None]


def make_game(
    env: str,
    sys: str,
    *,
    env_init: str = "TRUE",
    sys_init: str = "TRUE",
    env_safety: tuple[str, ...] = (),
    sys_safety: tuple[str, ...] = (),
    env_liveness: tuple[str, ...] = (),
    sys_liveness: tuple[str, ...] = (),
    name: str = "test",
) -> GR1Game:
    """A game from infix formulas; ``env``/``sys`` are space-separated variable names."""
    env_vars = tuple(env.split())
    sys_vars = tuple(sys.split())
    names = set(env_vars) | set(sys_vars)

    def part(texts: tuple[str, ...]) -> tuple[Conjunct, ...]:
        return tuple(
            Conjunct(parse_infix(t, names), Origin(kind="input", line=k + 1, text=t))
            for k, t in enumerate(texts)
        )

    return GR1Game(
        env_vars=env_vars,
        sys_vars=sys_vars,
        env_init=part((env_init,)),
        sys_init=part((sys_init,)),
        env_safety=part(env_safety),
        sys_safety=part(sys_safety),
        env_liveness=part(env_liveness),
        sys_liveness=part(sys_liveness),
        name=name,
    )


def _holds(f: Formula, cur: dict[str, bool], nxt: dict[str, bool]) -> bool:
    if any(primed for _, primed in variables(f)):
        return evaluate(f, cur, nxt)
    return evaluate(f, nxt, None)


def check_automaton(game: GR1Game, aut: Automaton, semantics: str = "standard") -> None:
    """Assert that ``aut`` is a winning strategy of ``game`` (explicit, brute force)."""
    env_init, sys_init = game.formula("env_init"), game.formula("sys_init")
    env_safety, sys_safety = game.formula("env_safety"), game.formula("sys_safety")
    values = {sid: {**s.inputs, **s.outputs} for sid, s in aut.states.items()}
    # initial states: every admissible initial input is covered by an initial state
    initial = [values[i] for i in aut.initial]
    for v in initial:
        assert evaluate(env_init, v) and evaluate(sys_init, v)
    for bits in itertools.product((False, True), repeat=len(game.env_vars)):
        x = dict(zip(game.env_vars, bits, strict=True))
        if semantics == "standard":
            mentioned = sorted({n for n, _ in variables(env_init)} & set(game.sys_vars))
            admissible = any(
                evaluate(env_init, x | dict(zip(mentioned, ys, strict=True)))
                for ys in itertools.product((False, True), repeat=len(mentioned))
            )
            if admissible:
                assert any(all(v[e] == x[e] for e in game.env_vars) for v in initial), x
    if semantics == "robotics":
        for bits in itertools.product((False, True), repeat=len(game.env_vars + game.sys_vars)):
            v = dict(zip(game.env_vars + game.sys_vars, bits, strict=True))
            if evaluate(env_init, v) and evaluate(sys_init, v):
                assert v in initial, v
    # safety: one successor per admissible env move, each satisfying sys safety
    graph: nx.DiGraph = nx.DiGraph()
    graph.add_nodes_from(aut.states)
    for sid, state in aut.states.items():
        cur = values[sid]
        succ_inputs = [tuple(values[t][e] for e in game.env_vars) for t in state.successors]
        assert len(succ_inputs) == len(set(succ_inputs)), f"state {sid}: two moves for one input"
        for t in state.successors:
            assert evaluate(sys_safety, cur, values[t]), f"{sid} -> {t} violates sys safety"
            graph.add_edge(sid, t)
        for bits in itertools.product((False, True), repeat=len(game.env_vars)):
            x = dict(zip(game.env_vars, bits, strict=True))
            # env safety never reads the system's next values (checked when a game is read)
            if evaluate(env_safety, cur, x | dict.fromkeys(game.sys_vars, False)):
                assert tuple(bits) in succ_inputs, f"state {sid}: no move for env input {x}"
    # liveness: no cycle that satisfies every assumption but avoids goal j
    for goal in game.sys_liveness:
        avoid = nx.DiGraph()
        avoid.add_nodes_from(aut.states)
        for a, b in graph.edges:
            if not _holds(goal.formula, values[a], values[b]):
                avoid.add_edge(a, b)
        for component in nx.strongly_connected_components(avoid):
            edges = [(a, b) for a, b in avoid.edges(component) if b in component]
            if not edges:
                continue
            fair = all(
                any(_holds(c.formula, values[a], values[b]) for a, b in edges)
                for c in game.env_liveness
            )
            assert not fair, f"a fair cycle through {sorted(component)[:5]} avoids goal {goal}"
