"""The explicit automaton of a symbolic strategy: breadth-first from the initial states.

A state is (valuation, goal counter). For each state the moves are chosen for *all* environment
moves at once, on BDDs over ``x', y'``, and then enumerated (one relational step per state rather
than a dozen substitutions per transition: AMBA 2's states have 64 environment moves each):

* ``P(x', y')``: the strategy's moves from this state, the cases of its goal restricted to it
  (the cases cover disjoint environment moves, first match wins: see
  :func:`~fprimepy.synth.strategy.build_strategy`), within both players' safety;
* of ``P``, per environment move, the first non-empty tier of: moves that reach the goal and land
  on a state already in the automaton (at the next counter), moves that do not and land on one
  (same counter), then new states: with ``prefer="progress"`` moves that reach the goal first
  (those that satisfy the most goals in a row before the others), with ``prefer="reuse"`` moves
  that keep the counter first;
* within the tier ONE move, the first in binary counting over the system's variables (false
  first, slugs's ``determinize``), as a BDD: ``sel := (sel & !v) | (sel & v & !\\E y'. sel & !v)``
  for each system variable ``v`` in turn;
* the counter skips every goal the transition satisfies (slugs's stutter avoidance).

The result is deterministic for a given game and variable order. ``max_states`` and
``max_transitions`` bound the work by what is enumerated, the same on every machine;
``max_seconds`` by the clock (checked at every transition).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from typing import Literal, TypeAlias

from fprimepy.logic import Automaton, AutState
from fprimepy.synth.backend import Bdd, Node
from fprimepy.synth.fixpoint import Semantics
from fprimepy.synth.strategy import SymbolicStrategy
from fprimepy.synth.symbolic import SymbolicGame

__all__ = ("Preference", "choose", "enumerate_automaton", "first_per")

Preference: TypeAlias = Literal["progress", "reuse"]

_CANDIDATES = 16
"""Initial states (standard semantics): at most this many system values compared per input."""


def _let(bdd: Bdd, values: dict[str, bool], u: Node) -> Node:
    """``u`` with ``values`` substituted (dd logs a warning for an empty substitution)."""
    return bdd.let(values, u) if values else u


def _assignments(bdd: Bdd, u: Node, care: tuple[str, ...]) -> list[dict[str, bool]]:
    """Every assignment of ``care`` satisfying ``u``, in a fixed order (binary counting)."""
    found = list(bdd.pick_iter(u, care_vars=set(care)))
    found.sort(key=lambda a: tuple(a[v] for v in care))
    return found


def _initial_states(
    g: SymbolicGame, z: Node, semantics: Semantics
) -> list[tuple[dict[str, bool], dict[str, bool]]]:
    bdd = g.bdd
    start = g.env_init & g.sys_init & z
    if semantics == "robotics":
        states = _assignments(bdd, start, g.unprimed)
        return [({v: a[v] for v in g.env_vars}, {v: a[v] for v in g.sys_vars}) for a in states]
    result = []
    for x in _assignments(bdd, bdd.exist(g.sys_vars, g.env_init), g.env_vars):
        choices = []
        for k, a in enumerate(bdd.pick_iter(_let(bdd, x, start), care_vars=set(g.sys_vars))):
            if k >= _CANDIDATES:
                break
            choices.append(a)
        if choices:
            result.append((x, min(choices, key=lambda a: tuple(a[v] for v in g.sys_vars))))
    return result


def first_per(bdd: Bdd, sel: Node, names: tuple[str, ...]) -> Node:
    """Of ``sel``, per valuation of the other variables the first valuation of ``names`` in
    binary counting (false first): ``sel := (sel & !v) | (sel & v & !\\E names. sel & !v)``."""
    for name in names:
        v = bdd.var(name)
        low = sel & ~v
        has_low = bdd.exist(names, low)
        sel = low | (sel & v & ~has_low)
    return sel


def choose(
    g: SymbolicGame,
    moves: Node,
    rank: int,
    goal: Callable[[int], Node],
    prefer: Preference = "progress",
    known: tuple[Node, Node] | None = None,
) -> Node:
    """Of ``moves`` (counter ``rank``), ONE system move per environment move, from the first
    non-empty tier (see the module): ``known`` are the valuations (over ``x', y'``) of the states
    already enumerated at counters ``rank + 1`` and ``rank``, ``None`` for no such tiers.
    ``goal(r)`` is guarantee ``r`` (over whatever ``moves`` ranges over). The same operator
    serves one state (``moves`` over ``x', y'``) and every state at once (over ``x, y, x', y'``).
    """
    bdd = g.bdd
    n_goals = len(g.sys_goals)
    after = (rank + 1) % n_goals
    reaching = moves & goal(rank)
    staying = moves & ~reaching
    # new states: the moves that satisfy the most goals in a row first (rank, rank + 1, ..)
    further = [reaching]
    while len(further) < n_goals:
        deeper = further[-1] & goal((rank + len(further)) % n_goals)
        if deeper == bdd.false:
            break
        further.append(deeper)
    progress = further[::-1]
    tiers = []
    if known is not None:
        landing = reaching & ~goal(after) if n_goals > 1 else reaching
        tiers = [landing & known[0], staying & known[1]]
    tiers += [*progress, staying] if prefer == "progress" else [staying, *progress]
    chosen = bdd.false
    covered = bdd.false
    for tier in tiers:
        tier = tier & ~covered
        if tier != bdd.false:
            chosen = chosen | tier
            covered = covered | bdd.exist(g.sys_primed, tier)
    return first_per(bdd, chosen, g.sys_primed)


class _Enumeration:
    """The automaton being built: states by key, their successors, and per goal counter the
    valuations (over ``x', y'``) of the states that have it."""

    def __init__(
        self,
        strategy: SymbolicStrategy,
        max_states: int | None,
        max_transitions: int | None,
        max_seconds: float | None,
    ) -> None:
        self.strategy = strategy
        self.g = g = strategy.game
        self.bdd = g.bdd
        self.n_goals = len(strategy.cases)
        self.ids: dict[tuple[tuple[bool, ...], int], int] = {}
        self.values: list[tuple[dict[str, bool], dict[str, bool], int]] = []
        self.successors: list[list[int]] = []
        self.queue: deque[int] = deque()
        self.visited = [self.bdd.false for _ in range(self.n_goals)]
        self.supports = [tuple(self.bdd.support(goal)) for goal in g.sys_goals]
        self.unprime = {g.primes[v]: v for v in g.primes}
        self.care = (*g.env_primed, *g.sys_primed)
        self.max_states, self.max_transitions = max_states, max_transitions
        self.max_seconds = max_seconds
        self.deadline = None if max_seconds is None else time.perf_counter() + max_seconds
        self.transitions = 0

    def state_id(self, x: dict[str, bool], y: dict[str, bool], rank: int) -> int:
        g = self.g
        key = (tuple(x[v] for v in g.env_vars) + tuple(y[v] for v in g.sys_vars), rank)
        found = self.ids.get(key)
        if found is not None:
            return found
        if self.max_states is not None and len(self.values) >= self.max_states:
            raise OverflowError(f"the explicit strategy has more than {self.max_states} states")
        sid = self.ids[key] = len(self.values)
        self.values.append((x, y, rank))
        self.successors.append([])
        self.queue.append(sid)
        cube = self.bdd.cube({g.primes[v]: b for v, b in (x | y).items()})
        self.visited[rank] = self.visited[rank] | cube
        return sid

    def count_transition(self) -> None:
        self.transitions += 1
        if self.max_transitions is not None and self.transitions > self.max_transitions:
            raise OverflowError(
                f"the explicit strategy has more than {self.max_transitions} transitions "
                f"({len(self.values)} states so far)"
            )
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise OverflowError(
                f"the explicit strategy takes more than {self.max_seconds:g} s to enumerate "
                f"({len(self.values)} states so far)"
            )

    def goal_at(self, rank: int, values: dict[str, bool]) -> Node:
        """Goal ``rank`` with the variables of ``values`` substituted."""
        support = self.supports[rank]
        return _let(
            self.bdd, {v: values[v] for v in support if v in values}, self.g.sys_goals[rank]
        )

    def advance(self, rank: int, transition: dict[str, bool]) -> int:
        """The next goal counter: skip every goal the transition satisfies (rho1 with slugs's
        stutter avoidance, so that no state waits on a goal it has just visited)."""
        for _ in range(self.n_goals):
            if self.goal_at(rank, transition) != self.bdd.true:
                return rank
            rank = (rank + 1) % self.n_goals
        return rank

    def moves(self, here: dict[str, bool], rank: int) -> Node:
        """``P(x', y')``: the strategy's moves from the state ``here`` with counter ``rank``."""
        bdd, g = self.bdd, self.g
        legal = _let(bdd, here, g.env_trans)
        sys_here = _let(bdd, here, g.sys_trans) & legal
        moves = bdd.false
        for case in self.strategy.cases[rank]:
            when = _let(bdd, here, case.when) & legal
            if when != bdd.false:
                moves = moves | (when & sys_here & _let(bdd, here, case.target))
        return moves

    def choose(self, here: dict[str, bool], rank: int, moves: Node, prefer: Preference) -> Node:
        """ONE move per environment move, from the first non-empty tier (see the module)."""
        after = (rank + 1) % self.n_goals
        known = (self.visited[after], self.visited[rank])
        return choose(self.g, moves, rank, lambda r: self.goal_at(r, here), prefer, known)

    def run(self, semantics: Semantics, prefer: Preference) -> Automaton:
        g = self.g
        initial = [
            self.state_id(x, y, 0) for x, y in _initial_states(g, self.strategy.z, semantics)
        ]
        unprime = self.unprime
        while self.queue:
            sid = self.queue.popleft()
            x, y, rank = self.values[sid]
            here = x | y
            chosen = self.choose(here, rank, self.moves(here, rank), prefer)
            for move in _assignments(self.bdd, chosen, self.care):
                self.count_transition()
                xs = {unprime[k]: move[k] for k in g.env_primed}
                ys = {unprime[k]: move[k] for k in g.sys_primed}
                new_rank = self.advance(rank, here | move)
                self.successors[sid].append(self.state_id(xs, ys, new_rank))
        states = {
            sid: AutState(
                id=sid, inputs=x, outputs=y, rank=rank, successors=tuple(self.successors[sid])
            )
            for sid, (x, y, rank) in enumerate(self.values)
        }
        return Automaton(
            env_vars=g.env_vars,
            sys_vars=g.sys_vars,
            states=states,
            initial=tuple(dict.fromkeys(initial)),
            region_encoding=g.game.region_encoding,
            meta={"semantics": semantics, "goals": str(self.n_goals), "backend": g.backend.name},
        )


def enumerate_automaton(
    strategy: SymbolicStrategy,
    semantics: Semantics = "standard",
    *,
    max_states: int | None = None,
    max_transitions: int | None = None,
    max_seconds: float | None = None,
    prefer: Preference = "progress",
) -> Automaton:
    """The explicit automaton of ``strategy``, breadth-first from the initial states.

    Ids are given in breadth-first order, environment moves in binary-counting order.

    Raises:
        OverflowError: when the automaton would exceed ``max_states`` states or
            ``max_transitions`` transitions, or the enumeration would take more than
            ``max_seconds``.
    """
    enumeration = _Enumeration(strategy, max_states, max_transitions, max_seconds)
    return enumeration.run(semantics, prefer)
