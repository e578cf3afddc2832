"""A strategy held as BDDs and stepped at run time, for strategies too large to enumerate.

The explicit :class:`~fprimepy.logic.Automaton` lists every state and successor; a game whose
environment has a dozen inputs multiplies them past any budget (GenBuf 10: more than 179,693
states). A :class:`SymbolicAutomaton` keeps instead, per goal counter ``j``:

* ``moves[j](x, y, x', y')``: the move the strategy makes, ONE ``y'`` for each state ``(x, y)``
  and environment move ``x'`` it allows (deterministic, so every run is replayable);
* ``goals[j](x, y, x', y')``: the guarantee ``J^s_j`` as a transition formula; a transition that
  satisfies it moves the counter on, past every goal it satisfies (slugs's stutter avoidance);
* ``reach[j](x, y)``: the states reachable with counter ``j`` (from ``init``, under ``moves``).

A state is ``(j, x, y)`` with ``(x, y)`` in ``reach[j]``. Its number is its place among all of
them, counter first, then the valuation in binary counting over :attr:`names` (false first), so
the number is the same in every process that loads the strategy (the executor, the simulator,
the ground system) and fits the executor's U32 telemetry. Numbers are computed by counting the
satisfying assignments below each branch of ``reach[j]`` (a BDD path count), not by listing.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, TypeAlias

from fprimepy.logic.automaton import Automaton, AutState
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.types import StateId, VarName

__all__ = ("Strategy", "SymbolicAutomaton", "first_assignment", "open_manager", "primed")

Bdd: TypeAlias = Any
"""A ``dd`` BDD manager (dd ships no type stubs)."""

Node: TypeAlias = Any
"""A ``dd`` BDD node."""

_CACHED = 4096  # decoded states kept (the executor and the simulator revisit a few)
_COUNTED = 1 << 16  # path counts kept (each keeps its BDD node alive)


def primed(name: VarName) -> str:
    """The BDD variable of ``name``'s next value (the solver's convention)."""
    return f"{name}'"


def open_manager() -> Bdd:
    """A BDD manager of ``dd.cudd`` when importable, else ``dd.autoref``; no reordering."""
    try:
        from dd import cudd as module
    except ImportError:  # pragma: no cover - CUDD is built with dd's wheels
        from dd import autoref as module
    bdd = module.BDD()
    bdd.configure(reordering=False)
    return bdd


def first_assignment(bdd: Bdd, u: Node, order: Sequence[str]) -> dict[str, bool] | None:
    """The first assignment of ``order`` satisfying ``u`` in binary counting (false first)."""
    if u == bdd.false:
        return None
    chosen: dict[str, bool] = {}
    for name in order:
        low = bdd.let({name: False}, u)
        if low != bdd.false:
            chosen[name], u = False, low
        else:
            chosen[name], u = True, bdd.let({name: True}, u)
    return chosen


@dataclass(eq=False)
class SymbolicAutomaton:
    """A deterministic goal-counter strategy as BDDs (see the module)."""

    env_vars: tuple[VarName, ...]
    sys_vars: tuple[VarName, ...]
    bdd: Bdd
    moves: tuple[Node, ...]
    goals: tuple[Node, ...]
    reach: tuple[Node, ...]
    init: Node
    assumptions: Node
    region_encoding: RegionEncoding | None = None
    meta: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.names: tuple[VarName, ...] = (*self.env_vars, *self.sys_vars)
        self.env_next = tuple(primed(v) for v in self.env_vars)
        self.sys_next = tuple(primed(v) for v in self.sys_vars)
        self._counts: dict[tuple[Node, int], int] = {}
        self._decoded: OrderedDict[StateId, AutState] = OrderedDict()

    # ------------------------------------------------------------------ numbering
    def _count(self, u: Node, free: int) -> int:
        """Assignments of ``free`` variables satisfying ``u`` (memoised on the node)."""
        if u == self.bdd.false:
            return 0
        key = (u, free)
        found = self._counts.get(key)
        if found is None:
            if len(self._counts) >= _COUNTED:  # a long run: start again rather than grow
                self._counts.clear()
            found = self._counts[key] = int(self.bdd.count(u, nvars=free))
        return found

    @cached_property
    def sizes(self) -> tuple[int, ...]:
        """The number of states with each goal counter."""
        return tuple(self._count(r, len(self.names)) for r in self.reach)

    @cached_property
    def _offsets(self) -> tuple[int, ...]:
        offsets, total = [], 0
        for size in self.sizes:
            offsets.append(total)
            total += size
        return tuple(offsets)

    def __len__(self) -> int:
        return sum(self.sizes)

    @cached_property
    def transition_count(self) -> int:
        """The (state, environment move) pairs the strategy has a move for."""
        free = 2 * len(self.names)
        return sum(
            int(self.bdd.count(r & m, nvars=free))
            for r, m in zip(self.reach, self.moves, strict=True)
        )

    def number(self, rank: int, values: Mapping[VarName, bool]) -> StateId | None:
        """The number of state ``(rank, values)``, or ``None`` when it is not reachable."""
        if not 0 <= rank < len(self.reach):
            return None
        u, index, free = self.reach[rank], self._offsets[rank], len(self.names)
        bdd = self.bdd
        for name in self.names:
            free -= 1
            low = bdd.let({name: False}, u)
            if values[name]:
                index += self._count(low, free)
                u = bdd.let({name: True}, u)
            else:
                u = low
            if u == bdd.false:
                return None
        return index

    def _decode(self, sid: StateId) -> tuple[int, dict[VarName, bool]]:
        if not 0 <= sid < len(self):
            raise KeyError(sid)
        rank = max(j for j, start in enumerate(self._offsets) if start <= sid and self.sizes[j])
        index = sid - self._offsets[rank]
        u, free, bdd = self.reach[rank], len(self.names), self.bdd
        values: dict[VarName, bool] = {}
        for name in self.names:
            free -= 1
            low = bdd.let({name: False}, u)
            below = self._count(low, free)
            if index < below:
                values[name], u = False, low
            else:
                index -= below
                values[name], u = True, bdd.let({name: True}, u)
        return rank, values

    def state(self, sid: StateId) -> AutState:
        """State ``sid`` (its valuation and goal counter; no successor list: see :meth:`step`).

        Raises:
            KeyError: if there is no state ``sid``.
        """
        found = self._decoded.get(sid)
        if found is not None:
            self._decoded.move_to_end(sid)
            return found
        rank, values = self._decode(sid)
        found = AutState(
            id=sid,
            inputs={v: values[v] for v in self.env_vars},
            outputs={v: values[v] for v in self.sys_vars},
            rank=rank,
        )
        self._decoded[sid] = found
        if len(self._decoded) > _CACHED:
            self._decoded.popitem(last=False)
        return found

    @property
    def states(self) -> Mapping[StateId, AutState]:
        """Every state by number, decoded on demand."""
        return _States(self)

    def region(self, sid: StateId) -> str | None:
        """The region of state ``sid``, when the strategy has a region encoding."""
        if self.region_encoding is None:
            return None
        return self.region_encoding.region_of(self.state(sid).outputs)

    # ------------------------------------------------------------------ running
    def _sensed(self, sensed: Mapping[VarName, bool]) -> dict[str, bool]:
        return {primed(v): bool(sensed[v]) for v in self.env_vars if v in sensed}

    def advance(self, rank: int, transition: Mapping[str, bool]) -> int:
        """The next goal counter: past every goal the transition satisfies."""
        n = len(self.goals)
        for _ in range(n):
            if self.bdd.let(dict(transition), self.goals[rank]) != self.bdd.true:
                return rank
            rank = (rank + 1) % n
        return rank

    def step(self, sid: StateId, sensed: Mapping[VarName, bool]) -> StateId | None:
        """The state the strategy moves to from ``sid`` when the environment's next values are
        ``sensed`` (an input not sensed takes its first allowed value, false first), or ``None``
        when those values break the environment's assumptions."""
        here = self.state(sid)
        values = {**here.inputs, **here.outputs}
        sensed_next = self._sensed(sensed)
        u = self.bdd.let({**values, **sensed_next}, self.moves[here.rank])
        free = tuple(primed(v) for v in self.env_vars if v not in sensed) + self.sys_next
        move = first_assignment(self.bdd, u, free)
        if move is None:
            return None
        nxt = {**sensed_next, **move}
        rank = self.advance(here.rank, {**values, **nxt})
        target = self.number(rank, {v: nxt[primed(v)] for v in self.names})
        if target is None:  # pragma: no cover - reach is closed under moves by construction
            raise RuntimeError(f"state #{sid}: the move leaves the strategy's reachable states")
        return target

    def _matching(self, sensed: Mapping[VarName, bool]) -> Node:
        return self.bdd.cube({v: bool(sensed[v]) for v in self.env_vars if v in sensed})

    def _lowest(self, where: Node, region: str | None = None) -> StateId | None:
        """The lowest-numbered state within ``where`` (over ``x, y``), in ``region`` if given."""
        if region is not None and self.region_encoding is not None:
            try:
                where = where & self.bdd.cube(self.region_encoding.valuation_of(region))
            except KeyError:
                return None
        for rank, reach in enumerate(self.reach):
            found = first_assignment(self.bdd, reach & where, self.names)
            if found is not None:
                return self.number(rank, found)
        return None

    def initial_state(
        self, sensed: Mapping[VarName, bool], region: str | None = None
    ) -> StateId | None:
        """The lowest-numbered initial state matching the sensed values (and ``region``)."""
        return self._lowest(self.init & self._matching(sensed), region)

    def find(
        self, inputs: Mapping[VarName, bool], outputs: Mapping[VarName, bool]
    ) -> StateId | None:
        """The lowest-numbered state with exactly these inputs and outputs."""
        values = {**inputs, **outputs}
        if set(values) != set(self.names):
            return None
        return self._lowest(self.bdd.cube(values))

    def closest(self, current: AutState, sensed: Mapping[VarName, bool]) -> StateId | None:
        """A state matching the sensed values whose outputs differ least from ``current``'s
        (then the lowest number): the states within distance ``d`` are a BDD built per ``d``."""
        bdd = self.bdd
        matching = self._matching(sensed)
        outputs = [(v, bool(current.outputs.get(v, False))) for v in self.sys_vars]
        for d in range(len(outputs) + 1):
            within = self._within(outputs, d)
            best = None
            for rank, reach in enumerate(self.reach):
                found = first_assignment(bdd, reach & matching & within, self.names)
                if found is not None:
                    best = self.number(rank, found)
                    break
            if best is not None:
                return best
        return None

    def _within(self, outputs: Sequence[tuple[VarName, bool]], d: int) -> Node:
        """The valuations whose ``outputs`` differ from the given values in at most ``d``."""
        bdd = self.bdd
        row = [bdd.true] * (d + 1)  # row[k]: at most k differences among the variables after
        for name, value in reversed(outputs):
            same = bdd.var(name) if value else ~bdd.var(name)
            row = [
                (same & row[k]) | (~same & row[k - 1]) if k else same & row[0] for k in range(d + 1)
            ]
        return row[d]

    def gap(self) -> tuple[StateId, dict[VarName, bool]] | None:
        """A state and an environment move its assumptions allow for which the strategy has no
        move (the lowest such state, the first such move), or ``None``."""
        bdd = self.bdd
        for rank, (reach, moves) in enumerate(zip(self.reach, self.moves, strict=True)):
            stuck = reach & self.assumptions & ~bdd.exist(self.sys_next, moves)
            found = first_assignment(bdd, stuck, (*self.names, *self.env_next))
            if found is not None:
                sid = self.number(rank, {v: found[v] for v in self.names})
                assert sid is not None
                return sid, {v: found[primed(v)] for v in self.env_vars}
        return None


class _States(Mapping[StateId, AutState]):
    """A read-only view of a symbolic strategy's states by number."""

    def __init__(self, automaton: SymbolicAutomaton) -> None:
        self._automaton = automaton

    def __getitem__(self, sid: StateId) -> AutState:
        return self._automaton.state(sid)

    def __contains__(self, sid: object) -> bool:
        return isinstance(sid, int) and 0 <= sid < len(self._automaton)

    def __iter__(self) -> Iterator[StateId]:
        return iter(range(len(self._automaton)))

    def __len__(self) -> int:
        return len(self._automaton)


Strategy: TypeAlias = Automaton | SymbolicAutomaton
"""A strategy the executor runs: explicit (every state listed) or symbolic (on BDDs)."""
