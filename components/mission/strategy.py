"""Running a strategy automaton: the thesis's Algorithms 3-1 and 3-2 as pure functions.

* :func:`next_state` (Algorithm 3-1, ``Strategy::getNextStateID``): the successor whose inputs match the
  sensed values. Among several, deterministic by default (prefer one that is not the current state,
  then the lowest id) or seeded-random, so a run can be replayed.
* :func:`transition_actions` (Algorithm 3-2, ``Strategy::runSingleTransition``): the actions to start
  and to stop between two states.
* :func:`find_gap`: a state where the strategy cannot go on (no successor matches some sensed values
  the environment assumptions allow), checked before a strategy is run.

Each takes an explicit automaton or a symbolic one (:class:`~fprimepy.logic.SymbolicAutomaton`),
whose one successor for the sensed values is computed on its BDDs rather than looked up.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from fprimepy.logic import AutState, Formula, Strategy, SymbolicAutomaton
from fprimepy.logic.formula import evaluate

__all__ = (
    "MAX_CHECKED_SENSORS",
    "Gap",
    "Transition",
    "closest_state",
    "find_gap",
    "initial_state",
    "matching_successors",
    "next_state",
    "transition_actions",
)


def _matches(state: AutState, sensors: Mapping[str, bool]) -> bool:
    return all(
        state.inputs.get(name, False) == value
        for name, value in sensors.items()
        if name in state.inputs
    )


def matching_successors(aut: Strategy, current: int, sensors: Mapping[str, bool]) -> list[int]:
    """The successors of ``current`` whose inputs equal the sensed values."""
    if isinstance(aut, SymbolicAutomaton):
        found = aut.step(current, sensors)
        return [] if found is None else [found]
    return [s for s in aut.states[current].successors if _matches(aut.states[s], sensors)]


def next_state(
    aut: Strategy, current: int, sensors: Mapping[str, bool], rng: random.Random | None = None
) -> int | None:
    """The successor to take (Algorithm 3-1), or ``None`` when no successor matches the sensed values."""
    if isinstance(aut, SymbolicAutomaton):
        return aut.step(current, sensors)
    candidates = matching_successors(aut, current, sensors)
    if not candidates:
        return None
    if rng is not None:
        return rng.choice(sorted(candidates))
    moving = [s for s in candidates if s != current]
    return min(moving) if moving else min(candidates)


def initial_state(
    aut: Strategy, sensors: Mapping[str, bool], region: str | None = None
) -> int | None:
    """The lowest-numbered initial state matching the sensed values (and the robot's region, if known)."""
    if isinstance(aut, SymbolicAutomaton):
        return aut.initial_state(sensors, region)
    pool = aut.initial or tuple(aut.states)
    for sid in sorted(pool):
        if _matches(aut.states[sid], sensors) and (
            region is None or aut.region(sid) in (None, region)
        ):
            return sid
    return None


def closest_state(aut: Strategy, current: AutState, sensors: Mapping[str, bool]) -> int | None:
    """A state matching the sensed values whose outputs differ least from ``current``'s (then lowest id)."""
    if isinstance(aut, SymbolicAutomaton):
        return aut.closest(current, sensors)
    best: tuple[int, int] | None = None
    for sid, state in aut.states.items():
        if not _matches(state, sensors):
            continue
        distance = sum(state.outputs.get(k) != v for k, v in current.outputs.items())
        if best is None or (distance, sid) < best:
            best = (distance, sid)
    return best[1] if best else None


@dataclass(frozen=True)
class Transition:
    """What changes between two states: actions to start and stop, and the region to go to."""

    start: tuple[str, ...]
    stop: tuple[str, ...]
    region: str | None


def transition_actions(aut: Strategy, current: int, nxt: int, actions: Sequence[str]) -> Transition:
    """Algorithm 3-2: an action true in ``nxt`` and not in ``current`` starts; the reverse stops."""
    cur, new = aut.states[current], aut.states[nxt]
    start = tuple(a for a in actions if new.outputs.get(a, False) and not cur.outputs.get(a, False))
    stop = tuple(a for a in actions if cur.outputs.get(a, False) and not new.outputs.get(a, False))
    return Transition(start, stop, aut.region(nxt))


MAX_CHECKED_SENSORS = 16  # find_gap tries every valuation of at most this many sensors


@dataclass(frozen=True)
class Gap:
    """Where a strategy cannot go on: in ``state``, for the sensed values ``sensed`` (``None``: for
    any), as ``reason`` says."""

    state: int
    sensed: Mapping[str, bool] | None
    reason: str


def _admissible(
    assumptions: Sequence[Formula], current: dict[str, bool], sensed: dict[str, bool]
) -> bool:
    for formula in assumptions:
        try:
            if not evaluate(formula, current, sensed):
                return False
        except KeyError:  # it speaks of something else: it does not rule these values out
            continue
    return True


def find_gap(
    aut: Strategy,
    sensors: Sequence[str],
    assumptions: Sequence[Formula] = (),
    *,
    max_sensors: int = MAX_CHECKED_SENSORS,
) -> Gap | None:
    """The first state (by id) from which the strategy cannot go on, or ``None``: a state without
    successors, a successor that is not a state, or sensed values no successor matches although
    the environment ``assumptions`` (safety formulas over the current state and the next sensed
    values) allow them. A sensor a successor does not mention matches either value, as in
    :func:`next_state`. Every valuation of the ``sensors`` is tried when there are at most
    ``max_sensors`` of them; with more, those no state mentions are left out (they match
    anything), and when even the others are too many only the first two checks are made.
    A symbolic strategy is checked on its BDDs, against the assumptions it carries, for every
    valuation of its inputs.
    """
    if isinstance(aut, SymbolicAutomaton):
        found = aut.gap()
        if found is None:
            return None
        sid, sensed = found
        text = " ".join(f"{n}[{int(v)}]" for n, v in sensed.items())
        return Gap(sid, sensed, f"state #{sid} has no successor for {text}")
    names = tuple(sensors)
    if len(names) > max_sensors:
        mentioned = {n for state in aut.states.values() for n in state.inputs}
        names = tuple(n for n in names if n in mentioned)
    valuations = (
        list(itertools.product((False, True), repeat=len(names)))
        if len(names) <= max_sensors
        else None
    )
    complete: dict[object, tuple[bool, ...] | None] = {}  # successor patterns (+ state) -> gap
    for sid in sorted(aut.states):
        state = aut.states[sid]
        if not state.successors:
            return Gap(sid, None, f"state #{sid} has no successor")
        patterns: set[tuple[bool | None, ...]] = set()
        for nxt in state.successors:
            succ = aut.states.get(nxt)
            if succ is None:
                return Gap(sid, None, f"successor #{nxt} of state #{sid} is not a state")
            patterns.add(tuple(succ.inputs.get(n) for n in names))
        if valuations is None:
            continue
        current = {**dict(state.inputs), **dict(state.outputs)}
        key: object = frozenset(patterns)
        if assumptions:
            key = (key, tuple(sorted(current.items())))
        if key not in complete:
            complete[key] = _uncovered(patterns, valuations, names, assumptions, current)
        missing = complete[key]
        if missing is not None:
            sensed = dict(zip(names, missing, strict=True))
            text = " ".join(f"{n}[{int(v)}]" for n, v in sensed.items())
            return Gap(sid, sensed, f"state #{sid} has no successor for {text}")
    return None


def _uncovered(
    patterns: set[tuple[bool | None, ...]],
    valuations: list[tuple[bool, ...]],
    names: tuple[str, ...],
    assumptions: Sequence[Formula],
    current: dict[str, bool],
) -> tuple[bool, ...] | None:
    """The first admissible valuation no pattern matches (``None`` is a wildcard), if any."""
    exact = all(None not in p for p in patterns)
    if exact and len(patterns) == len(valuations):
        return None
    for values in valuations:
        if exact:
            if values in patterns:
                continue
        elif any(
            all(p is None or p == v for p, v in zip(pat, values, strict=True)) for pat in patterns
        ):
            continue
        if _admissible(assumptions, current, dict(zip(names, values, strict=True))):
            return values
    return None
