"""The verdict on a failing specification, in the user's words."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from rich.console import Console, ConsoleOptions, RenderResult
from rich.text import Text

from fprimepy.logic import Conjunct
from fprimepy.synth.diagnosis.analysis import Agent, CauseName

__all__ = ("Diagnosis", "DiagnosisKind", "Part", "ltlmop_message")

DiagnosisKind = Literal["unsatisfiable", "unrealizable", "realizable"]
Part = Literal["init", "safety", "liveness"]

_KIND: dict[CauseName, DiagnosisKind] = {
    "init_unsat": "unsatisfiable",
    "trans_unsat": "unsatisfiable",
    "init_trans": "unsatisfiable",
    "goal_unsat": "unsatisfiable",
    "goal_trans": "unsatisfiable",
    "init_unrealizable": "unrealizable",
    "deadlock": "unrealizable",
    "livelock": "unrealizable",
    "realizable": "realizable",
}
_PART: dict[CauseName, Part | None] = {
    "init_unsat": "init",
    "trans_unsat": "safety",
    "init_trans": "init",
    "goal_unsat": "liveness",
    "goal_trans": "liveness",
    "init_unrealizable": "init",
    "deadlock": "safety",
    "livelock": "liveness",
    "realizable": None,
}


def kind_of(cause: CauseName) -> DiagnosisKind:
    return _KIND[cause]


def part_of(cause: CauseName) -> Part | None:
    return _PART[cause]


def ltlmop_message(agent: Agent | None, cause: CauseName, goals: tuple[int, ...]) -> str:
    """The line LTLMoP's analysis prints for this cause (``GROneDebug``; ltlmop.md §4.3)."""
    who = "System" if agent == "system" else "Environment"
    listed = " ".join(str(g) for g in goals)
    match cause:
        case "init_unsat":
            return f"{who} initial condition is unsatisfiable."
        case "trans_unsat":
            return f"{who} transition relation is unsatisfiable."
        case "init_trans":
            return f"{who} initial condition inconsistent with transition relation."
        case "goal_unsat":
            return f"{who} highlighted goal(s) unsatisfiable: {listed}"
        case "goal_trans":
            return f"{who} highlighted goal(s) inconsistent with transition relation: {listed}"
        case "init_unrealizable":
            return (
                f"{who} initial condition is unrealizable: the opponent can choose initial values "
                "that no allowed initial state matches."
            )
        case "deadlock":
            if agent == "system":
                return (
                    "System is unrealizable because the environment can force a safety violation."
                )
            return "Environment is unrealizable because the system can force a safety violation."
        case "livelock":
            return f"{who} highlighted goal(s) unrealizable: {listed}"
        case "realizable":
            return "Specification is realizable."


def _explanation(agent: Agent | None, cause: CauseName) -> str:
    match (agent, cause):
        case ("system", "init_unrealizable"):
            return "for some initial sensor values the robot has no allowed initial state"
        case ("system", "deadlock"):
            return (
                "the environment can drive the robot into a state with no allowed move (deadlock)"
            )
        case ("system", "livelock"):
            return "the environment can keep the robot from ever reaching the goal again (livelock)"
        case ("environment", "deadlock"):
            return "the robot can drive the environment into breaking its assumptions"
        case ("environment", "livelock"):
            return "the robot can keep the environment from meeting its assumption"
        case ("environment", _):
            return "the environment's assumptions cannot all hold, so any strategy is vacuous"
        case ("system", _):
            return "no behaviour at all meets these sentences, whatever the environment does"
    return "a strategy exists"


@dataclass(frozen=True)
class Diagnosis:
    """Why a specification has no (meaningful) strategy.

    ``kind``: ``"unsatisfiable"`` (no run meets the sentences, even with a cooperating opponent),
    ``"unrealizable"`` (the opponent can force a failure) or ``"realizable"``. ``agent``: whose
    sentences fail (``"system"``: the robot's guarantees; ``"environment"``: the assumptions, which
    makes a strategy vacuous). ``part``: ``"init"``, ``"safety"`` or ``"liveness"``. ``goals``:
    indices of the failing goals in the agent's liveness part. ``core``: a smallest set of the
    user's conjuncts that still fails this way.
    """

    kind: DiagnosisKind
    agent: Agent | None
    part: Part | None
    cause: CauseName
    goals: tuple[int, ...]
    message: str
    core: tuple[Conjunct, ...] = ()
    semantics: str = "standard"

    @property
    def goal(self) -> int | None:
        """The first failing goal's index, when a goal fails."""
        return self.goals[0] if self.goals else None

    @property
    def ok(self) -> bool:
        return self.kind == "realizable"

    def sentences(self) -> list[str]:
        """The core as the user's sentences, one line each (duplicates merged, in file order)."""
        seen: dict[str, tuple[int, str]] = {}
        for c in self.core:
            text = str(c.origin)
            seen.setdefault(text, (c.origin.line or 0, text))
        return [text for _, text in sorted(seen.values())]

    def __str__(self) -> str:
        lines = [self.message]
        if not self.ok:
            lines.append(f"  ({self.kind}: {_explanation(self.agent, self.cause)})")
            if self.core:
                lines.append("Smallest failing set of sentences:")
                lines += [f"  {s}" for s in self.sentences()]
        return "\n".join(lines)

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        if self.ok:
            yield Text(self.message, style="bold green")
            return
        yield Text(self.message, style="bold red")
        yield Text(f"  ({self.kind}: {_explanation(self.agent, self.cause)})")
        if self.core:
            yield Text("Smallest failing set of sentences:", style="bold")
            for s in self.sentences():
                yield Text(f"  {s}", style="cyan")
