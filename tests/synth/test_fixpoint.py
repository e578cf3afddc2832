"""The GR(1) fixpoints on tiny hand-written games whose answers are known by hand."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from fprimepy.logic import GR1Game
from fprimepy.synth import (
    attractor,
    build_symbolic,
    cpre_state,
    read_slugsin,
    solve,
    solve_fixpoint,
    winning_set,
)
from fprimepy.synth.progress import FixpointProgress
from tests.synth.synth_helpers import CORPUS, make_game


def door_game(*, env_opens_door: bool) -> GR1Game:
    """A robot shuttles between rooms a and b; it may only enter b while the door is open."""
    return make_game(
        "door_open",
        "in_b",
        sys_init="!in_b",
        sys_safety=("(!in_b & in_b') -> door_open'",),
        env_liveness=("door_open",) if env_opens_door else (),
        sys_liveness=("in_b", "!in_b"),
    )


def test_unrealizable_when_env_blocks_door() -> None:
    assert not solve(door_game(env_opens_door=False)).realizable


def test_realizable_when_env_must_open_the_door_infinitely_often() -> None:
    assert solve(door_game(env_opens_door=True)).realizable


def test_realizable_when_goal_reachable() -> None:
    game = make_game("", "at_goal", sys_init="!at_goal", sys_liveness=("at_goal",))
    assert solve(game).realizable


def test_unrealizable_when_goal_forbidden_by_safety() -> None:
    game = make_game("", "at_goal", sys_safety=("!at_goal'",), sys_liveness=("at_goal",))
    assert not solve(game).realizable


def trap_game() -> GR1Game:
    """Starting trapped, the robot can never reach the goal; starting free it always can."""
    return make_game(
        "",
        "trapped at_goal",
        sys_safety=("trapped -> (trapped' & !at_goal')", "!trapped -> !trapped'"),
        sys_liveness=("at_goal",),
    )


def test_robotics_semantics_rejects_losing_start_the_standard_one_accepts() -> None:
    assert solve(trap_game(), semantics="standard").realizable
    assert not solve(trap_game(), semantics="robotics").realizable


def test_winning_set_excludes_exactly_the_trapped_states() -> None:
    g = build_symbolic(trap_game())
    assert winning_set(g) == ~g.bdd.var("trapped")


def test_system_sees_the_environments_next_value_before_moving() -> None:
    # Mealy semantics: copying the environment's next value is possible
    game = make_game("x", "y", sys_safety=("y' <-> x'",), sys_liveness=("y",), env_liveness=("x",))
    assert solve(game).realizable


def test_system_cannot_predict_an_unconstrained_input() -> None:
    # y' must equal the value x will have one step later: no strategy can know it
    game = make_game("x", "y", sys_safety=("y <-> x'",))
    assert not solve(game).realizable


def test_environment_without_legal_moves_loses() -> None:
    game = make_game("x", "y", env_safety=("FALSE",), sys_liveness=("FALSE",))
    assert solve(game).realizable


def test_unsatisfiable_env_init_is_vacuously_realizable() -> None:
    game = make_game("x", "y", env_init="FALSE", sys_liveness=("FALSE",))
    assert solve(game).realizable


def test_unsatisfiable_sys_init_is_unrealizable() -> None:
    assert not solve(make_game("x", "y", sys_init="y & !y")).realizable


def test_sys_init_may_depend_on_the_initial_input() -> None:
    game = make_game("x", "y", sys_init="y <-> x", sys_safety=("y' <-> x'",))
    assert solve(game).realizable


def test_attractor_of_a_goal_the_system_can_always_reach_is_everything() -> None:
    g = build_symbolic(make_game("", "at_goal", sys_liveness=("at_goal",)))
    assert attractor(g, g.bdd.var("at_goal")) == g.bdd.true


def test_cpre_of_a_forbidden_state_is_empty() -> None:
    g = build_symbolic(make_game("", "a", sys_safety=("!a'",)))
    assert cpre_state(g, g.bdd.var("a")) == g.bdd.false


def test_early_exit_reports_a_superset_that_already_fails() -> None:
    game = door_game(env_opens_door=False)
    g = build_symbolic(game)
    fast = solve_fixpoint(g, early_exit=True)
    full = solve_fixpoint(g, early_exit=False)
    assert not fast.realizable and not full.realizable
    assert (full.z & ~fast.z) == g.bdd.false


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize(
    "name", ["grid_4x4_k2", "grid_4x4_k2_unreal", "gen_buf_realizable_5_genbuf"]
)
def test_fixpoint_recycling_does_not_change_the_winning_set(name: str) -> None:
    g = build_symbolic(read_slugsin(CORPUS / f"{name}.slugsin"))
    recycled = solve_fixpoint(g, early_exit=False, recycle=True)
    plain = solve_fixpoint(g, early_exit=False, recycle=False)
    assert recycled.z == plain.z
    assert recycled.stats.x_steps <= plain.stats.x_steps


def test_losing_initial_inputs_of_an_unrealizable_game_are_named() -> None:
    solution = solve(make_game("x", "y", sys_init="y", sys_safety=("x' -> !y'", "x' -> y'")))
    assert not solution.realizable
    assert solution.losing_initial() == solution.symbolic.bdd.true


def test_progress_stays_quiet_for_short_runs() -> None:
    out = io.StringIO()
    hook = FixpointProgress(True, delay=60.0, console=Console(file=out))
    with hook:
        solve_fixpoint(build_symbolic(door_game(env_opens_door=True)), progress=hook)
    assert hook.updates > 0
    assert out.getvalue() == ""


def test_progress_shows_round_goal_and_sizes_once_the_run_is_slow() -> None:
    out = io.StringIO()
    console = Console(file=out, force_terminal=True, width=80, color_system=None)
    with FixpointProgress(True, delay=0.0, console=console) as hook:
        hook("fixpoint", 2, 4, 3, 42)
    assert "fixpoint: round 2, goal 5, 3 Y steps, |Z| = 42 nodes" in out.getvalue()


def test_solution_renders_its_verdict_and_figures() -> None:
    out = io.StringIO()
    Console(file=out, width=80, color_system=None).print(solve(door_game(env_opens_door=True)))
    lines = out.getvalue().splitlines()
    assert lines[0] == "test: realizable (standard semantics, dd.cudd)"
    assert [line.split()[0] for line in lines[1:]] == [
        "BDD",
        "fixpoint",
        "iterations",
        "cpre",
        "winning",
        "transitions",
    ]


def test_stats_count_the_iterations() -> None:
    stats = solve(door_game(env_opens_door=True)).stats
    assert stats.rounds >= 1 and stats.y_steps >= 2 and stats.cpre_calls >= stats.y_steps
