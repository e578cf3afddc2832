"""``diagnose``: what fails in a specification with no strategy, and the smallest core."""

from __future__ import annotations

from fprimepy.errors import InputError
from fprimepy.logic import Automaton, GR1Game
from fprimepy.logic.game_checks import check_game
from fprimepy.synth.diagnosis.analysis import find_cause
from fprimepy.synth.diagnosis.core import minimal_core
from fprimepy.synth.diagnosis.counterstrategy import compute_counterstrategy
from fprimepy.synth.diagnosis.report import Diagnosis, kind_of, ltlmop_message, part_of
from fprimepy.synth.diagnosis.selection import Selection
from fprimepy.synth.fixpoint import Semantics
from fprimepy.synth.solver import SEMANTICS
from fprimepy.synth.symbolic import build_symbolic

__all__ = ("counterstrategy", "diagnose")


def _check_semantics(semantics: str) -> None:
    if semantics not in SEMANTICS:
        raise InputError(f"unknown semantics {semantics!r}; choose one of {', '.join(SEMANTICS)}")


def diagnose(
    game: GR1Game,
    *,
    semantics: Semantics = "standard",
    core: bool = True,
    backend: str | None = None,
) -> Diagnosis:
    """Say why ``game`` has no strategy, in LTLMoP's terms, with a minimal core of sentences.

    A realizable game whose assumptions cannot hold (or that the system can make fail) is reported
    as the environment's failure: its strategies are vacuous. Otherwise a realizable game gives
    ``kind == "realizable"``. ``core=False`` skips the core search (one solve per sentence).

    Raises:
        InputError: if the game is ill formed or ``semantics`` is unknown.
    """
    _check_semantics(semantics)
    check_game(game)
    sel = Selection(game, backend)
    cause = find_cause(sel, semantics)
    part = "sys_liveness" if cause.agent == "system" else "env_liveness"
    found = minimal_core(sel, cause) if core and cause.name != "realizable" else ()
    # several goals fail together: name those the core kept
    blamed = [i for i in found if i in cause.goals] or list(cause.goals)
    indices = tuple(sorted(i.index for i in blamed if i.part == part))
    return Diagnosis(
        kind=kind_of(cause.name),
        agent=cause.agent,
        part=part_of(cause.name),
        cause=cause.name,
        goals=indices,
        message=ltlmop_message(cause.agent, cause.name, indices),
        core=tuple(
            sorted(
                (item.conjunct for item in found),
                key=lambda c: (c.origin.file or "", c.origin.line or 0),
            )
        ),
        semantics=semantics,
    )


def counterstrategy(
    game: GR1Game,
    *,
    semantics: Semantics = "standard",
    max_states: int = 10_000,
    backend: str | None = None,
) -> Automaton:
    """The environment's winning counterstrategy as an explicit automaton (LTLMoP's counterstrategy
    ``.aut``: rank ``(i,j)``, every system answer a successor, checkmate states without any).

    It has no states when the system wins.

    Raises:
        InputError: if the game is ill formed.
        OverflowError: if it would have more than ``max_states`` states.
    """
    _check_semantics(semantics)
    check_game(game)
    symbolic = build_symbolic(game, backend)
    return compute_counterstrategy(symbolic, semantics).automaton(max_states=max_states)
