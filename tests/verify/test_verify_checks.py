"""The independent verifier on hand-made games whose strategies are known, correct and broken."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from rich.console import Console

from fprimepy.errors import InputError
from fprimepy.formats import read_automaton
from fprimepy.logic import (
    And,
    Automaton,
    AutState,
    Conjunct,
    GR1Game,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Origin,
    RegionEncoding,
    Var,
)
from fprimepy.verify import verify

DATA = Path(__file__).parent.parent / "data" / "aut"

fire, alarm = Var("fire"), Var("alarm")


def said(text: str, line: int) -> Origin:
    return Origin("sentence", "alarm.spec", line, text)


def alarm_game(*, env_init: bool = True, env_goal: bool = True) -> GR1Game:
    """Sound the alarm exactly when there is fire; the fire comes back infinitely often."""
    return GR1Game(
        env_vars=("fire",),
        sys_vars=("alarm",),
        env_init=(Conjunct(Not(fire), said("Env starts with false", 1)),) if env_init else (),
        sys_init=(Conjunct(Not(alarm), said("Robot starts with false", 2)),),
        sys_safety=(
            Conjunct(
                Iff(Next(alarm), Next(fire)),
                said("Do alarm if and only if you are sensing fire", 3),
            ),
        ),
        env_liveness=(Conjunct(fire, said("Infinitely often fire", 4)),) if env_goal else (),
        sys_liveness=(Conjunct(alarm, said("Infinitely often alarm", 5)),),
    )


def state(sid: int, f: int, a: int, succ: tuple[int, ...], rank: int = 0) -> AutState:
    return AutState(sid, {"fire": bool(f)}, {"alarm": bool(a)}, rank, succ)


def automaton(*states: AutState, initial: tuple[int, ...] = (0,)) -> Automaton:
    return Automaton(("fire",), ("alarm",), {s.id: s for s in states}, initial)


GOOD = automaton(state(0, 0, 0, (0, 1)), state(1, 1, 1, (0, 1)))


def test_correct_strategy_is_ok() -> None:
    report = verify(alarm_game(), GOOD)
    assert report.ok, str(report)
    assert report.complete
    assert (report.states, report.reachable, report.transitions) == (2, 2, 4)


def test_missing_successor_names_state_and_env_move() -> None:
    broken = automaton(state(0, 0, 0, (0,)), state(1, 1, 1, (0, 1)))
    report = verify(alarm_game(), broken)
    assert not report.ok
    (problem,) = report.problems
    assert problem.kind == "missing_successor"
    assert problem.states == (0,)
    assert dict(problem.valuation) == {"fire": True}
    assert "fire=1" in problem.message


def test_sys_safety_violation_names_the_sentence() -> None:
    broken = automaton(state(0, 0, 0, (0, 1)), state(1, 1, 0, (0, 1)))
    report = verify(alarm_game(env_goal=False), broken)
    kinds = {p.kind for p in report.problems}
    assert "sys_safety_violation" in kinds
    bad = report.of_kind("sys_safety_violation")
    assert {p.states for p in bad} == {(0, 1), (1, 1)}
    assert {p.states: p.trace for p in bad} == {(0, 1): (0,), (1, 1): (0, 1)}
    assert "    reached by 0 -> 1" in str(report)
    assert all(p.origin is not None and p.origin.line == 3 for p in bad)


def test_goal_avoiding_fair_cycle_is_a_violation() -> None:
    game = GR1Game(
        env_vars=("fire",),
        sys_vars=("alarm",),
        env_liveness=(Conjunct(fire, said("Infinitely often fire", 4)),),
        sys_liveness=(Conjunct(alarm, said("Infinitely often alarm", 5)),),
    )
    lazy = Automaton(
        ("fire",),
        ("alarm",),
        {
            0: state(0, 0, 0, (0, 1)),
            1: state(1, 1, 0, (0, 1)),
            2: state(2, 0, 0, (0, 1)),
            3: state(3, 1, 0, (0, 1)),
        },
        (0, 1),
    )
    report = verify(game, lazy)
    (problem,) = report.problems
    assert problem.kind == "goal_avoiding_cycle"
    assert problem.states == (0, 1)
    assert problem.origin is not None
    assert problem.origin.text == "Infinitely often alarm"


def test_unfair_goal_avoiding_cycle_is_not_a_violation() -> None:
    # The strategy never sounds the alarm while there is no fire, and the fire is not forever gone:
    # the only alarm-free cycle is the fire-free self-loop at state 0, which breaks the assumption.
    report = verify(alarm_game(), GOOD)
    assert not report.of_kind("goal_avoiding_cycle")
    # Without the assumption the same self-loop is a violation.
    report = verify(alarm_game(env_goal=False), GOOD)
    (problem,) = report.problems
    assert (problem.kind, problem.states) == ("goal_avoiding_cycle", (0,))


def test_missing_initial_state_for_an_allowed_env_valuation() -> None:
    both = automaton(state(0, 0, 0, (0, 1)), state(1, 1, 1, (0, 1)), initial=(0, 1))
    report = verify(alarm_game(env_init=False), both, semantics="standard")
    # fire=1 initially is allowed, and state 1 has it, but violates "Robot starts with false".
    kinds = [p.kind for p in report.problems]
    assert kinds == ["initial_state_violates_init", "missing_initial_state"]
    missing = report.of_kind("missing_initial_state")[0]
    assert dict(missing.valuation) == {"fire": True}


def test_robotics_semantics_needs_every_initial_valuation() -> None:
    game = GR1Game(
        env_vars=("fire",),
        sys_vars=("alarm",),
        env_init=(Conjunct(Not(fire)),),
        sys_liveness=(Conjunct(Or((alarm, Not(alarm)))),),
    )
    aut = automaton(state(0, 0, 0, (0, 1)), state(1, 1, 1, (0, 1)))
    assert verify(game, aut, semantics="standard").ok
    report = verify(game, aut, semantics="robotics")
    (problem,) = report.problems
    assert problem.kind == "missing_initial_state"
    assert dict(problem.valuation) == {"fire": False, "alarm": True}


def test_dead_end_state_misses_every_env_move() -> None:
    aut = automaton(state(0, 0, 0, (1,)), state(1, 1, 1, ()))
    report = verify(alarm_game(), aut)
    dead = [p for p in report.problems if p.kind == "missing_successor"]
    assert [p.states for p in dead] == [(0,), (1,)]
    assert "(2 moves lack one)" in dead[1].message


def test_goal_with_next_is_evaluated_on_transitions() -> None:
    # "infinitely often the alarm switches on": alarm is off now and on next.
    game = GR1Game(
        env_vars=("fire",),
        sys_vars=("alarm",),
        sys_liveness=(Conjunct(And((Not(alarm), Next(alarm)))),),
    )
    toggling = automaton(
        state(0, 0, 0, (1, 2)),
        state(1, 1, 1, (0, 3)),
        state(2, 0, 1, (0, 3)),
        state(3, 1, 0, (1, 2)),
        initial=(0, 3),
    )
    assert verify(game, toggling).ok
    steady = automaton(state(0, 0, 1, (0, 1)), state(1, 1, 1, (0, 1)), initial=(0, 1))
    (problem,) = verify(game, steady).problems
    assert problem.kind == "goal_avoiding_cycle"


def test_transitions_that_break_env_safety_are_not_checked() -> None:
    game = GR1Game(
        env_vars=("fire",),
        sys_vars=("alarm",),
        env_init=(Conjunct(Not(fire)),),
        env_safety=(Conjunct(Not(Next(fire))),),
        sys_safety=(Conjunct(Not(Next(alarm))),),
    )
    # state 1 is reachable only by the environment breaking "never fire": its alarm is no violation.
    aut = automaton(state(0, 0, 0, (0, 1)), state(1, 1, 1, (1,)))
    report = verify(game, aut)
    assert report.ok, str(report)
    assert report.reachable == 1


def test_variables_missing_from_the_automaton() -> None:
    aut = Automaton((), ("alarm",), {0: AutState(0, {}, {"alarm": False}, 0, (0,))}, (0,))
    (problem,) = verify(alarm_game(), aut).problems
    assert problem.kind == "variables"
    assert "'fire'" in problem.message


def test_dangling_successor() -> None:
    aut = automaton(state(0, 0, 0, (0, 7)))
    (problem,) = verify(alarm_game(), aut).problems
    assert problem.kind == "dangling_successor"


def test_enumeration_beyond_the_limit_is_reported_not_checked() -> None:
    names = tuple(f"x{i}" for i in range(6))
    game = GR1Game(
        env_vars=names,
        sys_vars=("y",),
        env_init=(Conjunct(And(tuple(Not(Var(n)) for n in names))),),
        env_safety=(Conjunct(Or(tuple(Next(Var(n)) for n in names))),),
    )
    zero = dict.fromkeys(names, False)
    aut = Automaton(names, ("y",), {0: AutState(0, zero, {"y": False}, 0, (0,))}, (0,))
    report = verify(game, aut, limit=16)
    assert not report.complete
    assert any("environment moves" in r and "limit of 16" in r for r in report.unchecked)
    assert any("initial coverage" in r for r in report.unchecked)


def test_many_free_inputs_are_counted_not_enumerated() -> None:
    names = tuple(f"x{i}" for i in range(40))
    game = GR1Game(env_vars=names, sys_vars=("y",))
    zero = dict.fromkeys(names, False)
    aut = Automaton(names, ("y",), {0: AutState(0, zero, {"y": False}, 0, (0,))}, (0,))
    report = verify(game, aut)
    assert report.complete
    missing = report.of_kind("missing_initial_state")
    assert missing
    assert f"({2**40 - 1} such valuations)" in missing[0].message
    assert report.of_kind("missing_successor")


def test_report_renders_with_rich() -> None:
    broken = automaton(state(0, 0, 0, (0,)), state(1, 1, 1, (0, 1)))
    console = Console(file=io.StringIO(), width=100, color_system=None)
    console.print(verify(alarm_game(), broken))
    assert console.file.getvalue() == (  # type: ignore[attr-defined]
        "WRONG: 1 problem (1 reachable of 2 states, 3 transitions, standard semantics)\n"
        "  missing successor: state 0 has no successor for the environment move fire=1\n"
    )
    console = Console(file=io.StringIO(), width=100, color_system=None)
    console.print(verify(alarm_game(), GOOD))
    assert console.file.getvalue().startswith("OK: the strategy satisfies")  # type: ignore[attr-defined]


# -- LTLMoP's demo: sensor person, action radio, regions r1-r2-r3-r4 in a line --

person, radio = Var("person"), Var("radio")
b0, b1 = Var("bit0"), Var("bit1")
ENC = RegionEncoding(("r1", "r2", "r3", "r4"), ("bit0", "bit1"))


def code(i: int, nxt: bool = False) -> And:
    hi, lo = (Next(b0), Next(b1)) if nxt else (b0, b1)
    return And((hi if i & 2 else Not(hi), lo if i & 1 else Not(lo)))


def demo_game(*, assume_no_person: bool = True) -> GR1Game:
    spec = "demo.spec"
    topology = tuple(
        Conjunct(
            Implies(code(i), Or(tuple(code(j, True) for j in (i - 1, i, i + 1) if 0 <= j < 4))),
            Origin("topology", text=f"r{i + 1}"),
        )
        for i in range(4)
    )
    return GR1Game(
        env_vars=("person",),
        sys_vars=("radio", "bit0", "bit1"),
        env_init=(Conjunct(Not(person), Origin("sentence", spec, 30, "Env starts with false")),),
        sys_init=(
            Conjunct(
                And((code(0), Not(radio))), Origin("sentence", spec, 31, "Robot starts in r1")
            ),
        ),
        sys_safety=(
            Conjunct(Iff(Next(person), Next(radio)), Origin("sentence", spec, 33, "Do radio iff")),
            Conjunct(
                Implies(Next(person), And((Iff(Next(b0), b0), Iff(Next(b1), b1)))),
                Origin("sentence", spec, 34, "If you are sensing person then stay there"),
            ),
            *topology,
        ),
        env_liveness=(
            (Conjunct(Not(person), Origin("sentence", spec, 32, "Infinitely often not person")),)
            if assume_no_person
            else ()
        ),
        sys_liveness=(
            Conjunct(code(0), Origin("sentence", spec, 35, "Visit r1")),
            Conjunct(code(3), Origin("sentence", spec, 36, "Visit r4")),
        ),
        region_encoding=ENC,
    )


def test_ltlmop_demo_aut_verifies_under_both_semantics() -> None:
    aut = read_automaton(DATA / "demo.aut", region_encoding=ENC)
    assert aut.env_vars == ("person",)  # from demo.spec's Sensors, as LTLMoP reads it
    for semantics in ("standard", "robotics"):
        report = verify(demo_game(), aut, semantics=semantics)
        assert report.ok, str(report)
        assert report.reachable == 12


def test_ltlmop_demo_without_assumption_fails_on_visit_r4() -> None:
    aut = read_automaton(DATA / "demo.aut", region_encoding=ENC)
    report = verify(demo_game(assume_no_person=False), aut)
    goals = {p.origin.text for p in report.of_kind("goal_avoiding_cycle") if p.origin}
    assert goals == {"Visit r1", "Visit r4"}


def test_unknown_semantics_is_an_input_error() -> None:
    with pytest.raises(InputError, match="unknown semantics 'fast'"):
        verify(alarm_game(), GOOD, semantics="fast")  # type: ignore[arg-type]


def test_verifier_shares_no_code_with_the_solver() -> None:
    import subprocess
    import sys

    probe = "import sys, fprimepy.verify; print(sorted(m for m in sys.modules if 'synth' in m))"
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=60
    )
    assert result.stdout.strip() == "[]"
