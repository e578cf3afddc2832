"""The verifier on strategies the solver extracted: real games, real strategies, and the same
strategies deliberately broken."""

from __future__ import annotations

from dataclasses import replace

import pytest

from fprimepy.formats import parse_aut_text, to_aut_text
from fprimepy.logic import Automaton, GR1Game
from fprimepy.synth import read_slugsin, solve
from fprimepy.verify import verify
from tests.shared import shared_path

GR1 = shared_path("corpus/gr1")
LTLMOP = shared_path("corpus/ltlmop")

pytestmark = pytest.mark.usefixtures("corpus")


def strategy(game: GR1Game, semantics: str) -> Automaton:
    solution = solve(game, semantics=semantics)  # type: ignore[arg-type]
    assert solution.realizable
    return solution.strategy(max_states=5000)


@pytest.mark.parametrize("name", ["grid_4x4_k2", "amba_ahb_realizable_amba_ahb_1"])
def test_solver_strategy_of_a_benchmark_verifies(name: str) -> None:
    game = read_slugsin(GR1 / f"{name}.slugsin")
    report = verify(game, strategy(game, "standard"))
    assert report.ok, str(report)
    assert report.complete


@pytest.mark.parametrize("semantics", ["standard", "robotics"])
def test_solver_strategy_of_ltlmop_firefighting_verifies(semantics: str) -> None:
    from fprimepy.spec import compile_path

    game = compile_path(str(LTLMOP / "firefighting" / "firefighting.spec")).game
    aut = strategy(game, semantics)
    report = verify(game, aut, semantics=semantics)  # type: ignore[arg-type]
    assert report.ok, str(report)
    # and again after a round trip through LTLMoP's .aut text
    back = parse_aut_text(to_aut_text(aut), env_vars=game.env_vars)
    assert verify(game, back, semantics=semantics).ok  # type: ignore[arg-type]


def broken(aut: Automaton, sid: int, **changes: object) -> Automaton:
    states = dict(aut.states)
    states[sid] = replace(states[sid], **changes)  # type: ignore[arg-type]
    return replace(aut, states=states)


def test_dropping_a_successor_of_a_solver_strategy_is_caught() -> None:
    game = read_slugsin(GR1 / "grid_4x4_k2.slugsin")
    aut = strategy(game, "standard")
    sid = next(s for s, st in aut.states.items() if len(st.successors) > 1)
    bad = broken(aut, sid, successors=aut.states[sid].successors[1:])
    report = verify(game, bad)
    assert [p.kind for p in report.problems] == ["missing_successor"]
    assert report.problems[0].states == (sid,)


def test_a_strategy_that_stops_chasing_its_goal_is_caught() -> None:
    game = read_slugsin(GR1 / "grid_4x4_k2.slugsin")
    aut = strategy(game, "standard")
    # a self-loop on the start state: the environment may keep the robot there forever, with its
    # own goals (no obstacle) met, and the robot never reaches the other grid cells
    start = aut.initial[0]
    lazy = broken(aut, start, successors=(start, *aut.states[start].successors))
    report = verify(game, lazy)
    assert {p.kind for p in report.problems} == {"goal_avoiding_cycle"}
    assert {p.states for p in report.problems} == {(start,)}
    assert len(report.problems) == len(game.sys_liveness) - 1
