"""The symbolic controller: a strategy the executor runs on BDDs, without enumerating it.

From the first-match cases of :func:`~fprimepy.synth.strategy.build_strategy`, per goal counter
``j`` (over ``x, y, x', y'``; ``P_j`` is ``SymbolicStrategy.moves[j]``, within both players'
safety):

* ``D_j := first_y'(tiers(P_j))``: the explicit enumeration's choice
  (:func:`~fprimepy.synth.explicit.choose`) made for every state at once, without its tiers of
  states already enumerated: per environment move the moves that satisfy the most goals in a
  row, else those that keep the counter, then the first ``y'`` in binary counting;
* the counter moves from ``j`` to ``r`` on ``A_{j,r} := J_j & .. & J_{r-1} & !J_r`` (past every
  goal the transition satisfies; back to ``j`` when it satisfies all of them);
* the initial states: ``env_init & sys_init & Z`` (robotics semantics), or of those, per
  initial input, the first ``y`` in binary counting (standard semantics);
* ``R_j := mu R. init_j | \\/_i unprime(\\E x, y. R_i & D_i & A_{i,j})``: the states reachable with
  counter ``j``, a breadth-first image per counter.

Its number of states (``sum_j |R_j|``) is what an explicit enumeration with these choices would
list; it is counted on the BDDs, not listed.
"""

from __future__ import annotations

from fprimepy.logic.symbolic_automaton import SymbolicAutomaton
from fprimepy.synth.backend import Node
from fprimepy.synth.explicit import choose, first_per
from fprimepy.synth.fixpoint import Semantics
from fprimepy.synth.strategy import SymbolicStrategy

__all__ = ("build_controller",)


def _counter_moves(goals: tuple[Node, ...], j: int, true: Node, false: Node) -> list[Node]:
    """``A_{j,r}`` for every ``r`` (FALSE where the counter cannot go)."""
    n = len(goals)
    parts = [false] * n
    prefix, r = true, j
    for _ in range(n):
        parts[r] = parts[r] | (prefix & ~goals[r])
        prefix = prefix & goals[r]
        r = (r + 1) % n
        if prefix == false:
            return parts
    parts[j] = parts[j] | prefix  # every goal satisfied: a full turn, back to j
    return parts


def build_controller(strategy: SymbolicStrategy, semantics: Semantics) -> SymbolicAutomaton:
    """The deterministic symbolic controller of ``strategy`` (see the module), in its manager."""
    g = strategy.game
    bdd, be = g.bdd, g.backend
    n = len(strategy.cases)
    goals = tuple(g.sys_goals)
    moves = tuple(choose(g, strategy.moves[j], j, lambda r: goals[r], "progress") for j in range(n))
    start = g.env_init & g.sys_init & strategy.z
    if semantics == "standard":
        start = first_per(bdd, start, g.sys_vars)
    steps = [
        [(r, moves[j] & a) for r, a in enumerate(_counter_moves(goals, j, bdd.true, bdd.false))]
        for j in range(n)
    ]
    reach = [bdd.false] * n
    frontier = [start] + [bdd.false] * (n - 1)
    while any(f != bdd.false for f in frontier):
        reach = [r | f for r, f in zip(reach, frontier, strict=True)]
        found = [bdd.false] * n
        for j in range(n):
            if frontier[j] == bdd.false:
                continue
            for r, step in steps[j]:
                if step != bdd.false:
                    found[r] = found[r] | be.and_exists(frontier[j], step, g.unprimed)
        frontier = [g.unprime(f) & ~r for f, r in zip(found, reach, strict=True)]
    return SymbolicAutomaton(
        env_vars=g.env_vars,
        sys_vars=g.sys_vars,
        bdd=bdd,
        moves=moves,
        goals=goals,
        reach=tuple(reach),
        init=start,
        assumptions=g.env_trans,
        region_encoding=g.game.region_encoding,
        meta={"semantics": semantics, "goals": str(n), "backend": be.name},
    )
