"""Explicit strategy automata: what synthesis writes and the executor runs.

A state fixes a value for every environment and system variable. ``rank`` is the index of the system
goal the strategy is pursuing in that state (JTLV/slugs's goal counter; LTLMoP's ``.aut`` "rank").
``successors`` lists the states the strategy may move to; which one is taken depends on the
environment's next values (the sensed inputs).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.types import StateId, VarName

__all__ = ("AutState", "Automaton", "CounterAutState")


@dataclass(frozen=True)
class AutState:
    id: StateId
    inputs: Mapping[VarName, bool]
    outputs: Mapping[VarName, bool]
    rank: int = 0
    successors: tuple[StateId, ...] = ()

    def value(self, var: VarName) -> bool:
        if var in self.inputs:
            return self.inputs[var]
        return self.outputs[var]


@dataclass(frozen=True)
class CounterAutState(AutState):
    """A state of an environment counterstrategy.

    ``rank`` is the system goal ``j`` the environment prevents (``-1`` before one is chosen) and
    ``env_goal`` the environment goal ``i`` it pursues.
    """

    env_goal: int = 0


@dataclass(frozen=True)
class Automaton:
    """An explicit strategy: states by id, and the ids of the initial states."""

    env_vars: tuple[VarName, ...]
    sys_vars: tuple[VarName, ...]
    states: Mapping[StateId, AutState]
    initial: tuple[StateId, ...] = ()
    region_encoding: RegionEncoding | None = None
    meta: Mapping[str, str] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.states)

    def region(self, state: StateId) -> str | None:
        """The region a state is in, when the automaton has a region encoding."""
        if self.region_encoding is None:
            return None
        return self.region_encoding.region_of(self.states[state].outputs)
