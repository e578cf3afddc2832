"""Strategy extraction: the explicit automaton wins, progresses towards its goal, and is small."""

from __future__ import annotations

import pytest

from fprimepy.logic import GR1Game
from fprimepy.synth import Unrealizable, read_slugsin, solve
from tests.synth.synth_helpers import CORPUS, Checker, make_game


def door_game() -> GR1Game:
    return make_game(
        "door_open",
        "in_b",
        sys_init="!in_b",
        sys_safety=("(!in_b & in_b') -> door_open'",),
        env_liveness=("door_open",),
        sys_liveness=("in_b", "!in_b"),
    )


def test_door_strategy_enters_b_as_soon_as_the_door_opens(check_strategy: Checker) -> None:
    game = door_game()
    aut = solve(game).strategy()
    check_strategy(game, aut, "standard")
    start = aut.states[aut.initial[0]]
    assert start.outputs == {"in_b": False} and start.rank == 0
    opened = next(aut.states[t] for t in start.successors if aut.states[t].inputs["door_open"])
    assert opened.outputs == {"in_b": True}
    # goal 0 (in_b) reached on the way in: the robot now pursues goal 1 (!in_b)
    assert opened.rank == 1


def test_goal_counter_skips_goals_the_same_move_satisfies(check_strategy: Checker) -> None:
    game = make_game("", "a b", sys_liveness=("a", "b", "a & b"))
    aut = solve(game).strategy()
    check_strategy(game, aut, "standard")
    ranks = {s.rank for s in aut.states.values()}
    # one move to a & b satisfies all three goals: the counter never needs to rest on 1 or 2
    assert ranks == {0}


def test_robotics_strategy_starts_in_every_initial_state(check_strategy: Checker) -> None:
    game = make_game("x", "y", sys_safety=("y' <-> x'",), env_liveness=("x",), sys_liveness=("y",))
    aut = solve(game, semantics="robotics").strategy()
    check_strategy(game, aut, "robotics")
    assert len(aut.initial) == 4


def test_standard_strategy_picks_one_output_per_initial_input(check_strategy: Checker) -> None:
    game = make_game("x", "y", sys_safety=("y' <-> x'",), env_liveness=("x",), sys_liveness=("y",))
    aut = solve(game).strategy()
    check_strategy(game, aut, "standard")
    assert len(aut.initial) == 2


def test_unrealizable_game_has_no_strategy() -> None:
    solution = solve(make_game("", "a", sys_safety=("!a'",), sys_liveness=("a",)))
    with pytest.raises(Unrealizable, match="unrealizable"):
        solution.strategy()


def test_state_ids_are_breadth_first_and_deterministic() -> None:
    game = door_game()
    first, second = solve(game).strategy(), solve(game).strategy()
    assert first.initial == (0, 1)  # door closed, door open
    assert [(s.inputs, s.outputs, s.rank, s.successors) for s in first.states.values()] == [
        (s.inputs, s.outputs, s.rank, s.successors) for s in second.states.values()
    ]
    order = [t for s in first.states.values() for t in s.successors if t > s.id]
    assert order == sorted(order)


@pytest.mark.usefixtures("corpus")
def test_max_states_bounds_the_enumeration() -> None:
    solution = solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin"))
    with pytest.raises(OverflowError, match="more than 10 states"):
        solution.strategy(max_states=10)


@pytest.mark.usefixtures("corpus")
def test_max_transitions_bounds_the_enumeration_by_work_not_by_the_clock() -> None:
    solution = solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin"))
    whole = solution.strategy()
    transitions = sum(len(s.successors) for s in whole.states.values())
    assert transitions > 20
    with pytest.raises(OverflowError, match="more than 20 transitions"):
        solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin")).strategy(max_transitions=20)
    exact = solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin")).strategy(
        max_transitions=transitions
    )
    assert len(exact) == len(whole)  # the budget is exact: the same on every machine


@pytest.mark.usefixtures("corpus")
def test_max_seconds_is_checked_within_a_state_too() -> None:
    solution = solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin"))
    with pytest.raises(OverflowError, match="more than 0 s to enumerate"):
        solution.strategy(max_seconds=0.0)


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("name", ["grid_4x4_k2", "amba_ahb_realizable_amba_ahb_1"])
def test_corpus_strategy_is_winning(name: str, check_strategy: Checker) -> None:
    game = read_slugsin(CORPUS / f"{name}.slugsin")
    aut = solve(game).strategy()
    check_strategy(game, aut, "standard")


@pytest.mark.usefixtures("corpus")
def test_grid_4x4_strategy_is_smaller_than_slugs() -> None:
    aut = solve(read_slugsin(CORPUS / "grid_4x4_k2.slugsin")).strategy()
    assert len(aut) < 193  # slugs --explicitStrategy: 193 states
