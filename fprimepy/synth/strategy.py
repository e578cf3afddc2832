"""Strategy extraction: a memoryful strategy with one goal counter (JTLV / slugs style).

From the layers of the last fixpoint round (Bloem et al. 2012, Sec. 5), goal ``j``'s positional
strategy is built as slugs does: scanning the layers ``(r, i)`` in order, every (state, env move)
takes the moves of the *first* entry that covers it, so the robot always makes progress:

* rho1: in layer ``r = 0`` the move reaches ``J^s_j`` inside the winning set; then the counter
  switches to the next goal (skipping over goals the same move also satisfies);
* rho2: in layer ``r > 0`` the move descends to ``Y[j][r-1]``, a lower basin layer;
* rho3: otherwise the move stays in ``X[j][r][i]`` while the environment violates ``J^e_i``.

:class:`SymbolicStrategy` keeps, per goal, the ordered list of cases ``(when, target)``: in the
(state, env move) pairs ``when`` the system moves into ``target`` (slugs's ``strategyDumpingData``).
The per-goal relations ``moves[j](x, y, x', y')`` are built from them only on demand (for a dump):
they are much larger than the cases (AMBA 3: ~100k nodes per goal, and most of the extraction
time). :func:`enumerate_automaton` turns the cases into an explicit
:class:`~fprimepy.logic.Automaton` breadth-first from the initial states, choosing ONE system
move per state and environment move (preferring a state already in the automaton).
"""

from __future__ import annotations

import json
import os
import time
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, TypeAlias

from fprimepy.logic import Automaton, AutState
from fprimepy.synth.backend import Bdd, Node
from fprimepy.synth.fixpoint import Semantics, WinningRegion
from fprimepy.synth.symbolic import SymbolicGame

__all__ = ("Case", "Preference", "SymbolicStrategy", "build_strategy", "enumerate_automaton")

Preference: TypeAlias = Literal["progress", "reuse"]

_CANDIDATES = 16
"""At most this many system moves are compared per (state, env move) when choosing one."""


@dataclass(frozen=True)
class Case:
    """In the (state, env move) pairs ``when`` (over ``x, y, x'``), move into ``target``."""

    when: Node
    target: Node


@dataclass
class SymbolicStrategy:
    """Goal ``j``'s cases ``cases[j]`` (first match wins) and the winning set ``z``."""

    game: SymbolicGame
    z: Node
    cases: list[list[Case]]
    _moves: list[Node] | None = None

    @property
    def moves(self) -> list[Node]:
        """Goal ``j``'s move relation over ``x, y, x', y'``: ``\\/_k when_k & target_k``, within
        both players' safety (built on first use)."""
        if self._moves is None:
            g = self.game
            bdd = g.bdd
            self._moves = []
            for cases in self.cases:
                relation = bdd.false
                for case in cases:
                    relation = relation | (case.when & case.target & g.sys_trans)
                self._moves.append(relation & g.env_trans)
        return self._moves

    def dump(self, path: str | Path) -> None:
        """Write the relations (and ``z``) with dd's JSON dump, and a sidecar ``.vars.json``.

        The sidecar names the environment and system variables, their primed copies and the roots
        (``z``, ``goal_0`` ..), so another process can load the file with ``bdd.load``; roots
        that are constant (TRUE/FALSE) are listed under ``constants`` instead of being dumped.
        """
        path = Path(path)
        bdd = self.game.bdd
        named = {"z": self.z} | {f"goal_{j}": m for j, m in enumerate(self.moves)}
        # dd's JSON loader cannot read constant roots: those go to the sidecar
        constants = {k: u == bdd.true for k, u in named.items() if u in (bdd.true, bdd.false)}
        roots = {k: u for k, u in named.items() if k not in constants}
        # written atomically: a temporary file in the same folder, then a rename
        partial = path.with_name(f".{path.name}.partial")
        if roots:
            bdd.dump(str(partial), roots=roots, filetype="json")
        else:
            partial.write_text(json.dumps({"level_of_var": {}, "roots": {}}) + "\n")
        sidecar = {
            "env_vars": list(self.game.env_vars),
            "sys_vars": list(self.game.sys_vars),
            "primed": self.game.primes,
            "roots": list(named),
            "constants": constants,
            "goal_count": len(self.cases),
        }
        sidecar_path = path.with_suffix(".vars.json")
        sidecar_partial = sidecar_path.with_name(f".{sidecar_path.name}.partial")
        sidecar_partial.write_text(json.dumps(sidecar, indent=1) + "\n")
        os.replace(partial, path)
        os.replace(sidecar_partial, sidecar_path)


def build_strategy(g: SymbolicGame, region: WinningRegion) -> SymbolicStrategy:
    """Goal-by-goal positional strategies from the stored layers (slugs's extraction order).

    For layer ``(r, i)`` with target ``T = (J^s_j & Z') | Y[r-1]' | (!J^e_i & X[r][i]')``, the
    (state, env move) pairs not covered yet from which ``X[r][i]`` can move into ``T`` (one
    relational product ``\\E y' . sys_trans & T``) become the case ``(when, T)``.
    """
    bdd = g.bdd
    be = g.backend
    z_next = g.prime(region.z)
    not_assumptions = [~a for a in g.env_goals]
    per_goal: list[list[Case]] = []
    for goal, layers in zip(g.sys_goals, region.layers, strict=True):
        reach_goal = goal & z_next
        covered = bdd.false
        below = bdd.false
        cases: list[Case] = []
        for y, xs in zip(layers.y, layers.x, strict=True):
            live = reach_goal | g.prime(below)
            for x, not_a in zip(xs, not_assumptions, strict=True):
                target = live | (not_a & g.prime(x))
                when = x & be.and_exists(g.sys_trans, target, g.sys_primed) & ~covered
                if when != bdd.false:
                    cases.append(Case(when, target))
                    covered = covered | when
            below = y
        per_goal.append(cases)
    return SymbolicStrategy(g, region.z, per_goal)


def _let(bdd: Bdd, values: dict[str, bool], u: Node) -> Node:
    """``u`` with ``values`` substituted (dd logs a warning for an empty substitution)."""
    return bdd.let(values, u) if values else u


def _assignments(bdd: Bdd, u: Node, care: tuple[str, ...]) -> list[dict[str, bool]]:
    """Every assignment of ``care`` satisfying ``u``, in a fixed order (binary counting)."""
    found = list(bdd.pick_iter(u, care_vars=set(care)))
    found.sort(key=lambda a: tuple(a[v] for v in care))
    return found


def _first(bdd: Bdd, u: Node, care: tuple[str, ...], limit: int) -> Iterator[dict[str, bool]]:
    for k, a in enumerate(bdd.pick_iter(u, care_vars=set(care))):
        if k >= limit:
            return
        yield a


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
        choices = list(_first(bdd, _let(bdd, x, start), g.sys_vars, _CANDIDATES))
        if choices:
            result.append((x, min(choices, key=lambda a: tuple(a[v] for v in g.sys_vars))))
    return result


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

    ``max_states`` and ``max_transitions`` bound the work by what is enumerated, so that whether
    a strategy is within them is the same on every machine; ``max_seconds`` bounds it by the
    clock (checked at every transition, so a state with many environment moves cannot overrun
    it).

    A state is (valuation, goal counter); ids are given in breadth-first order, environment moves
    in binary-counting order, so the result is deterministic for a given variable order.

    Per (state, env move) ONE system move is kept: a move into a state already in the automaton
    when there is one; otherwise ``prefer="progress"`` takes a move that reaches the pursued goal
    (satisfying the most goals at once), ``prefer="reuse"`` a move that keeps the goal counter
    (fewer counter values). Measured: grid 16x16 1,574 states with "progress" vs 1,798 with
    "reuse"; GenBuf 5 13,742 vs 8,503.

    Raises:
        OverflowError: when the automaton would exceed ``max_states`` states or
            ``max_transitions`` transitions, or the enumeration would take more than
            ``max_seconds``.
    """
    deadline = None if max_seconds is None else time.perf_counter() + max_seconds
    g = strategy.game
    bdd = g.bdd
    n_goals = len(strategy.cases)
    env, sys = g.env_vars, g.sys_vars
    env_p, sys_p = g.env_primed, g.sys_primed
    unprime = {g.primes[v]: v for v in g.primes}
    ids: dict[tuple[tuple[bool, ...], int], int] = {}
    values: list[tuple[dict[str, bool], dict[str, bool], int]] = []
    successors: list[list[int]] = []
    queue: deque[int] = deque()
    # visited[c]: the valuations (over x', y') of the states with goal counter c, as a BDD
    visited = [bdd.false for _ in range(n_goals)]
    supports = [tuple(bdd.support(goal)) for goal in g.sys_goals]

    def state_id(x: dict[str, bool], y: dict[str, bool], rank: int) -> int:
        key = (tuple(x[v] for v in env) + tuple(y[v] for v in sys), rank)
        found = ids.get(key)
        if found is not None:
            return found
        if max_states is not None and len(values) >= max_states:
            raise OverflowError(f"the explicit strategy has more than {max_states} states")
        ids[key] = len(values)
        values.append((x, y, rank))
        successors.append([])
        queue.append(ids[key])
        visited[rank] = visited[rank] | bdd.cube({g.primes[v]: b for v, b in (x | y).items()})
        return ids[key]

    def advance(rank: int, transition: dict[str, bool]) -> tuple[int, int]:
        """The next goal counter and how many goals the transition satisfied.

        rho1 with slugs's stutter avoidance: the counter skips every goal the transition
        already satisfies (so no state waits on a goal it has just visited).
        """
        for done in range(n_goals):
            if _let(bdd, {v: transition[v] for v in supports[rank]}, g.sys_goals[rank]) != bdd.true:
                return rank, done
            rank = (rank + 1) % n_goals
        return rank, n_goals

    def choose(
        here: dict[str, bool],
        rank: int,
        x_next: dict[str, bool],
        options: Node,
        goal_here: Node,
        next_goal_here: Node,
    ) -> tuple[dict[str, bool], int] | None:
        """ONE system move: into a state already in the automaton when possible (a move that
        reaches the goal first), else the move satisfying the most goals at once."""
        reached = _let(bdd, x_next, goal_here) & options
        if reached != bdd.false:
            # fast path, symbolically: a move that reaches this goal but not the next one lands
            # on counter rank + 1; is such a state already in the automaton?
            after = (rank + 1) % n_goals
            lands = reached if n_goals == 1 else reached & ~_let(bdd, x_next, next_goal_here)
            known = lands & _let(bdd, x_next, visited[after])
            if known != bdd.false:
                return _one(known), after
        moved: list[tuple[int, dict[str, bool], int]] = []
        for y_next in _first(bdd, reached, sys_p, _CANDIDATES):
            new_rank, progress = advance(rank, here | x_next | y_next)
            ys = {unprime[k]: b for k, b in y_next.items()}
            if (tuple(x_next[k] for k in env_p) + tuple(ys[v] for v in sys), new_rank) in ids:
                return ys, new_rank
            moved.append((progress, ys, new_rank))
        staying = options & ~reached
        known = staying & _let(bdd, x_next, visited[rank])
        if known != bdd.false:
            return _one(known), rank
        if moved and (prefer == "progress" or staying == bdd.false):
            progress, ys, new_rank = max(moved, key=lambda m: m[0])
            return ys, new_rank
        if staying != bdd.false:
            return _one(staying), rank
        return None

    def _one(u: Node) -> dict[str, bool]:
        y_next = next(iter(_first(bdd, u, sys_p, 1)))
        return {unprime[k]: b for k, b in y_next.items()}

    transitions = 0

    def count_transition() -> None:
        nonlocal transitions
        transitions += 1
        if max_transitions is not None and transitions > max_transitions:
            raise OverflowError(
                f"the explicit strategy has more than {max_transitions} transitions "
                f"({len(values)} states so far)"
            )
        if deadline is not None and time.perf_counter() > deadline:
            raise OverflowError(
                f"the explicit strategy takes more than {max_seconds:g} s to enumerate "
                f"({len(values)} states so far)"
            )

    initial = [state_id(x, y, 0) for x, y in _initial_states(g, strategy.z, semantics)]
    while queue:
        sid = queue.popleft()
        x, y, rank = values[sid]
        here = x | y
        # the cases restricted to this state: env moves (over x') and their targets
        whens = [_let(bdd, here, case.when) for case in strategy.cases[rank]]
        legal = _let(bdd, here, g.env_trans)
        sys_here = _let(bdd, here, g.sys_trans)
        # the cases are disjoint (each covers only what the earlier ones left): every env
        # move is in exactly one of them
        moves = [
            (x_next, index)
            for index, when in enumerate(whens)
            if when != bdd.false
            for x_next in _assignments(bdd, when & legal, env_p)
        ]
        moves.sort(key=lambda move: tuple(move[0][v] for v in env_p))
        goal_here = _let(bdd, {v: here[v] for v in supports[rank] if v in here}, g.sys_goals[rank])
        after = (rank + 1) % n_goals
        next_goal_here = _let(
            bdd, {v: here[v] for v in supports[after] if v in here}, g.sys_goals[after]
        )
        targets: dict[int, Node] = {}
        for x_next, index in moves:
            count_transition()
            if index not in targets:
                targets[index] = sys_here & _let(bdd, here, strategy.cases[rank][index].target)
            options = _let(bdd, x_next, targets[index])
            picked = choose(here, rank, x_next, options, goal_here, next_goal_here)
            if picked is not None:
                xs = {unprime[k]: b for k, b in x_next.items()}
                successors[sid].append(state_id(xs, picked[0], picked[1]))
    states = {
        sid: AutState(
            id=sid,
            inputs=x,
            outputs=y,
            rank=rank,
            successors=tuple(successors[sid]),
        )
        for sid, (x, y, rank) in enumerate(values)
    }
    return Automaton(
        env_vars=env,
        sys_vars=sys,
        states=states,
        initial=tuple(dict.fromkeys(initial)),
        region_encoding=g.game.region_encoding,
        meta={"semantics": semantics, "goals": str(n_goals), "backend": g.backend.name},
    )
