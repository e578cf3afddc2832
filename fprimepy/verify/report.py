"""What the verifier found: a list of problems, each naming the states and the user's sentence."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from rich.console import Console, ConsoleOptions, RenderResult
from rich.text import Text

from fprimepy.logic.game import Origin
from fprimepy.logic.types import StateId, VarName

__all__ = ("Problem", "ProblemKind", "VerificationReport")

ProblemKind = Literal[
    "variables",
    "dangling_successor",
    "missing_initial_state",
    "initial_state_violates_init",
    "missing_successor",
    "sys_safety_violation",
    "goal_avoiding_cycle",
]

_TITLES: dict[ProblemKind, str] = {
    "variables": "variables",
    "dangling_successor": "dangling successor",
    "missing_initial_state": "missing initial state",
    "initial_state_violates_init": "bad initial state",
    "missing_successor": "missing successor",
    "sys_safety_violation": "safety violation",
    "goal_avoiding_cycle": "goal never reached",
}


def format_valuation(values: Mapping[VarName, bool]) -> str:
    """``fire=1 person=0`` in the given order."""
    return " ".join(f"{k}={int(v)}" for k, v in values.items())


@dataclass(frozen=True)
class Problem:
    """One way the automaton fails the game.

    ``states`` are the automaton states involved (for a transition: source then target; for a
    cycle: the strongly connected set of states); ``origin`` is the conjunct the problem is about
    (the violated safety sentence, the goal that is never reached), when there is one;
    ``valuation`` is an example assignment (a missing environment move or initial valuation);
    ``trace`` a shortest path of the automaton from an initial state to the first of ``states``.
    """

    kind: ProblemKind
    message: str
    states: tuple[StateId, ...] = ()
    origin: Origin | None = None
    valuation: Mapping[VarName, bool] = field(default_factory=dict)
    trace: tuple[StateId, ...] = ()

    def trace_text(self) -> str:
        """``reached by 0 -> 3 -> 5`` (empty when the problem is at an initial state)."""
        if len(self.trace) < 2:
            return ""
        return "reached by " + " -> ".join(str(s) for s in self.trace)

    def __str__(self) -> str:
        text = f"{_TITLES[self.kind]}: {self.message}"
        if self.origin is not None:
            text += f"\n    {self.origin}"
        if self.trace_text():
            text += f"\n    {self.trace_text()}"
        return text


@dataclass(frozen=True)
class VerificationReport:
    """The verdict: ``ok`` when no problem was found.

    ``unchecked`` lists the checks that could not be carried out completely, with the reason
    (e.g. too many environment moves to enumerate); ``ok`` speaks only for the checks that ran, so
    ``complete`` tells whether that is all of them.
    """

    problems: tuple[Problem, ...]
    unchecked: tuple[str, ...] = ()
    semantics: str = "standard"
    states: int = 0
    reachable: int = 0
    transitions: int = 0

    @property
    def ok(self) -> bool:
        return not self.problems

    @property
    def complete(self) -> bool:
        return not self.unchecked

    def of_kind(self, kind: ProblemKind) -> tuple[Problem, ...]:
        return tuple(p for p in self.problems if p.kind == kind)

    def summary(self) -> str:
        size = (
            f"{self.reachable} reachable of {self.states} states, {self.transitions} transitions, "
            f"{self.semantics} semantics"
        )
        if self.ok:
            return f"OK: the strategy satisfies the specification ({size})"
        n = len(self.problems)
        return f"WRONG: {n} problem{'s' if n != 1 else ''} ({size})"

    def __str__(self) -> str:
        lines = [self.summary()]
        lines += [f"  {p}".replace("\n", "\n  ") for p in self.problems]
        lines += [f"  not checked: {reason}" for reason in self.unchecked]
        return "\n".join(lines)

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        yield Text(self.summary(), style="bold green" if self.ok else "bold red")
        for p in self.problems:
            line = Text("  ")
            line.append(f"{_TITLES[p.kind]}: ", style="bold")
            line.append(p.message)
            yield line
            if p.origin is not None:
                yield Text(f"      {p.origin}", style="cyan")
            if p.trace_text():
                yield Text(f"      {p.trace_text()}", style="dim")
        for reason in self.unchecked:
            yield Text(f"  not checked: {reason}", style="yellow")
