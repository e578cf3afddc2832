"""Running a strategy automaton: the thesis's Algorithms 3-1 and 3-2 as pure functions.

* :func:`next_state` (Algorithm 3-1, ``Strategy::getNextStateID``): the successor whose inputs match the
  sensed values. Among several, deterministic by default (prefer one that is not the current state,
  then the lowest id) or seeded-random, so a run can be replayed.
* :func:`transition_actions` (Algorithm 3-2, ``Strategy::runSingleTransition``): the actions to start
  and to stop between two states.
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from fprimepy.logic import Automaton, AutState

__all__ = (
    "Transition",
    "closest_state",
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


def matching_successors(aut: Automaton, current: int, sensors: Mapping[str, bool]) -> list[int]:
    """The successors of ``current`` whose inputs equal the sensed values."""
    return [s for s in aut.states[current].successors if _matches(aut.states[s], sensors)]


def next_state(
    aut: Automaton, current: int, sensors: Mapping[str, bool], rng: random.Random | None = None
) -> int | None:
    """The successor to take (Algorithm 3-1), or ``None`` when no successor matches the sensed values."""
    candidates = matching_successors(aut, current, sensors)
    if not candidates:
        return None
    if rng is not None:
        return rng.choice(sorted(candidates))
    moving = [s for s in candidates if s != current]
    return min(moving) if moving else min(candidates)


def initial_state(
    aut: Automaton, sensors: Mapping[str, bool], region: str | None = None
) -> int | None:
    """The lowest-numbered initial state matching the sensed values (and the robot's region, if known)."""
    pool = aut.initial or tuple(aut.states)
    for sid in sorted(pool):
        if _matches(aut.states[sid], sensors) and (
            region is None or aut.region(sid) in (None, region)
        ):
            return sid
    return None


def closest_state(aut: Automaton, current: AutState, sensors: Mapping[str, bool]) -> int | None:
    """A state matching the sensed values whose outputs differ least from ``current``'s (then lowest id)."""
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


def transition_actions(
    aut: Automaton, current: int, nxt: int, actions: Sequence[str]
) -> Transition:
    """Algorithm 3-2: an action true in ``nxt`` and not in ``current`` starts; the reverse stops."""
    cur, new = aut.states[current], aut.states[nxt]
    start = tuple(a for a in actions if new.outputs.get(a, False) and not cur.outputs.get(a, False))
    stop = tuple(a for a in actions if cur.outputs.get(a, False) and not new.outputs.get(a, False))
    return Transition(start, stop, aut.region(nxt))
