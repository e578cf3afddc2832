"""The symbolic controller: a deterministic strategy on BDDs, its state numbers and its checker."""

from __future__ import annotations

import dataclasses
import random

import pytest

from fprimepy.logic import Formula, Not, SymbolicAutomaton, Var
from fprimepy.logic.game import Conjunct
from fprimepy.synth import Solution, read_slugsin, solve
from fprimepy.synth.explicit import first_per
from fprimepy.verify import symbolic as symbolic_module
from fprimepy.verify import verify_symbolic
from tests.synth.synth_helpers import CORPUS
from tests.synth.test_strategy import door_game


def moves_of(c: SymbolicAutomaton, sid: int) -> list[dict[str, bool]]:
    """Every environment move the assumptions allow from state ``sid``."""
    state = c.state(sid)
    allowed = c.bdd.let({**state.inputs, **state.outputs}, c.assumptions)
    found = c.bdd.pick_iter(allowed, care_vars=set(c.env_next))
    return [{v: move[f"{v}'"] for v in c.env_vars} for move in found]


def every_state(c: SymbolicAutomaton) -> set[int]:
    """The states reached from the initial ones by stepping, breadth first."""
    start = c.initial_state({})
    assert start is not None
    seen, todo = {start}, [start]
    initial = c.bdd.pick_iter(c.init, care_vars=set(c.names))
    for values in initial:
        sid = c.find({v: values[v] for v in c.env_vars}, {v: values[v] for v in c.sys_vars})
        assert sid is not None
        if sid not in seen:
            seen.add(sid)
            todo.append(sid)
    while todo:
        sid = todo.pop()
        for sensed in moves_of(c, sid):
            nxt = c.step(sid, sensed)
            assert nxt is not None, (sid, sensed)
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("semantics", ["standard", "robotics"])
def test_the_controller_numbers_each_state_it_reaches_once(semantics: str) -> None:
    game = read_slugsin(CORPUS / "grid_4x4_k2.slugsin")
    c = solve(game, semantics=semantics).controller()  # type: ignore[arg-type]
    assert every_state(c) == set(range(len(c)))
    for sid in range(len(c)):
        state = c.state(sid)
        assert c.number(state.rank, {**state.inputs, **state.outputs}) == sid


def test_the_door_controller_enters_b_when_the_door_opens_and_moves_its_counter_on() -> None:
    c = solve(door_game()).controller()
    start = c.initial_state({"door_open": False})
    assert start is not None and c.state(start).outputs == {"in_b": False}
    inside = c.step(start, {"door_open": True})
    assert inside is not None
    assert c.state(inside).outputs == {"in_b": True} and c.state(inside).rank == 1
    assert c.step(start, {"door_open": False}) is not None  # waits at the door


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize(
    ("name", "states"),
    [
        ("grid_4x4_k2.slugsin", 111),  # explicit: 99 (it reuses states it has)
        ("amba_ahb_realizable_amba_ahb_1.slugsin", 33),  # explicit: 33
        ("gen_buf_realizable_5_genbuf.json", 6_901),  # explicit: 6,855
    ],
)
def test_corpus_controllers_are_verified_and_count_their_states(name: str, states: int) -> None:
    from fprimepy.synth import read_game_json

    path = CORPUS / name
    game = read_game_json(path) if path.suffix == ".json" else read_slugsin(path)
    c = solve(game).controller()
    report = verify_symbolic(game, c)
    assert report.ok, str(report)
    assert len(c) == report.reachable == states


@pytest.mark.usefixtures("corpus")
def test_genbuf_10_runs_symbolically_where_its_explicit_strategy_is_past_any_budget() -> None:
    from fprimepy.synth import read_game_json

    game = read_game_json(CORPUS / "gen_buf_realizable_10_genbuf.json")
    c = solve(game).controller()
    assert len(c) == 543_723  # the explicit enumeration passes 179,693 states at 5 M transitions
    assert verify_symbolic(game, c).ok
    rng, sid = random.Random(7), c.initial_state({})
    assert sid is not None
    for _ in range(200):
        nxt = c.step(sid, rng.choice(moves_of(c, sid)))
        assert nxt is not None and 0 <= nxt < len(c)
        sid = nxt


def _grid() -> tuple[Solution, SymbolicAutomaton]:
    solution = solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin"))
    return solution, solution.controller()


@pytest.mark.usefixtures("corpus")
def test_the_checker_names_a_missing_move() -> None:
    solution, c = _grid()
    broken = dataclasses.replace(c, moves=(c.bdd.false, *c.moves[1:]))
    report = verify_symbolic(solution.game, broken)
    (problem,) = report.of_kind("missing_successor")
    assert problem.message.startswith("goal counter 0, state ")
    assert "no move for the input " in problem.message


@pytest.mark.usefixtures("corpus")
def test_the_checker_names_the_goal_a_counter_never_reaches() -> None:
    solution, c = _grid()
    broken = dataclasses.replace(c, moves=(c.moves[1],) * len(c.moves))
    report = verify_symbolic(solution.game, broken)
    assert not report.ok
    (cycle,) = report.of_kind("goal_avoiding_cycle")
    assert cycle.origin == solution.game.sys_liveness[0].origin


@pytest.mark.usefixtures("corpus")
def test_the_checker_names_the_safety_conjunct_a_move_breaks() -> None:
    solution, c = _grid()
    g = solution.symbolic
    reckless = first_per(c.bdd, g.env_trans & ~g.sys_trans, g.sys_primed)
    broken = dataclasses.replace(c, moves=(reckless,) * len(c.moves))
    (problem,) = verify_symbolic(solution.game, broken).of_kind("sys_safety_violation")
    assert problem.origin in {s.origin for s in solution.game.sys_safety}


@pytest.mark.usefixtures("corpus")
def test_the_checker_names_initial_states_against_the_initial_conditions() -> None:
    solution, c = _grid()
    report = verify_symbolic(solution.game, dataclasses.replace(c, init=~c.init))
    kinds = {p.kind for p in report.problems}
    assert {"missing_initial_state", "initial_state_violates_init"} <= kinds


@pytest.mark.usefixtures("corpus")
def test_the_general_liveness_check_agrees_with_the_per_counter_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    solution, c = _grid()
    broken = dataclasses.replace(c, moves=(c.moves[1],) * len(c.moves))
    fast = (verify_symbolic(solution.game, c).ok, verify_symbolic(solution.game, broken).ok)
    monkeypatch.setattr(symbolic_module, "_same_goal", lambda *_: False)
    slow = (verify_symbolic(solution.game, c).ok, verify_symbolic(solution.game, broken).ok)
    assert fast == slow == (True, False)


def test_the_checker_refuses_a_strategy_over_other_variables() -> None:
    c = solve(door_game()).controller()
    other = dataclasses.replace(door_game(), sys_vars=("in_c",))
    (problem,) = verify_symbolic(other, c).problems
    assert problem.kind == "variables"


def test_the_checker_builds_formulas_nested_thirty_thousand_deep() -> None:
    game = door_game()
    deep: Formula = Var("in_b")
    for _ in range(30_000):
        deep = Not(Not(deep))
    goals = (Conjunct(deep, game.sys_liveness[0].origin), game.sys_liveness[1])
    deeper = dataclasses.replace(game, sys_liveness=goals)
    assert verify_symbolic(deeper, solve(game).controller()).ok
