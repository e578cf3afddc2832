"""Diagnosis of failing specifications on hand-made games: the cause in LTLMoP's words, the
minimal core of sentences, the counterstrategy, and the interactive replay."""

from __future__ import annotations

import io
from collections.abc import Callable, Iterator

import pytest
from rich.console import Console

from fprimepy.formats import CounterAutState, to_aut_text
from fprimepy.logic import (
    TRUE,
    And,
    Conjunct,
    GR1Game,
    Iff,
    Implies,
    Next,
    Not,
    Origin,
    RegionEncoding,
    Var,
)
from fprimepy.synth import solve
from fprimepy.synth.diagnosis import counterstrategy, diagnose, explain

fire, alarm = Var("fire"), Var("alarm")


def c(formula: object, text: str, line: int) -> Conjunct:
    return Conjunct(formula, Origin("sentence", "a.spec", line, text))  # type: ignore[arg-type]


def game(**parts: tuple[Conjunct, ...]) -> GR1Game:
    return GR1Game(("fire",), ("alarm",), **parts)  # type: ignore[arg-type]


ALWAYS_QUIET = c(Not(Next(alarm)), "Always not alarm", 1)
ALARM_ON_FIRE = c(Implies(Next(fire), Next(alarm)), "If you are sensing fire then do alarm", 2)
QUIET_ON_FIRE = c(
    Implies(Next(fire), Not(Next(alarm))), "If you are sensing fire then do not alarm", 3
)
VISIT_ALARM = c(alarm, "Infinitely often alarm", 4)
VISIT_TRUE = c(TRUE, "Infinitely often true", 5)


def test_deadlock_when_env_can_force_safety_violation() -> None:
    d = diagnose(game(sys_safety=(ALWAYS_QUIET, ALARM_ON_FIRE), sys_liveness=(VISIT_TRUE,)))
    assert (d.kind, d.agent, d.part, d.cause) == ("unrealizable", "system", "safety", "deadlock")
    assert (
        d.message == "System is unrealizable because the environment can force a safety violation."
    )
    assert d.core == (ALWAYS_QUIET, ALARM_ON_FIRE)


def test_livelock_names_the_goal_the_environment_prevents() -> None:
    d = diagnose(game(sys_safety=(QUIET_ON_FIRE,), sys_liveness=(VISIT_TRUE, VISIT_ALARM)))
    assert (d.kind, d.part, d.cause) == ("unrealizable", "liveness", "livelock")
    assert d.goal == 1
    assert d.message == "System highlighted goal(s) unrealizable: 1"
    assert d.core == (QUIET_ON_FIRE, VISIT_ALARM)


def test_goal_unsatisfiable_reports_goal_index() -> None:
    never = c(And((alarm, Not(alarm))), "Infinitely often alarm and not alarm", 6)
    d = diagnose(game(sys_liveness=(VISIT_TRUE, never)))
    assert (d.kind, d.cause, d.goals) == ("unsatisfiable", "goal_unsat", (1,))
    assert d.message == "System highlighted goal(s) unsatisfiable: 1"
    assert d.core == (never,)


def test_goal_inconsistent_with_transition_relation() -> None:
    d = diagnose(game(sys_safety=(ALWAYS_QUIET, ALARM_ON_FIRE), sys_liveness=(VISIT_ALARM,)))
    # both the deadlock and the goal fail; the goal is unsatisfiable even with a kind environment
    assert d.message == "System highlighted goal(s) inconsistent with transition relation: 0"
    assert d.core == (ALWAYS_QUIET, VISIT_ALARM)


def test_initial_condition_unsatisfiable() -> None:
    on, off = c(alarm, "Robot starts with alarm", 7), c(Not(alarm), "Robot starts with false", 8)
    d = diagnose(game(sys_init=(on, off)))
    assert (d.kind, d.part, d.message) == (
        "unsatisfiable",
        "init",
        "System initial condition is unsatisfiable.",
    )
    assert d.core == (on, off)


def test_initial_condition_inconsistent_with_transition_relation() -> None:
    on = c(alarm, "Robot starts with alarm", 7)
    stay = c(Iff(Next(alarm), alarm), "alarm stays", 9)
    flip = c(Iff(Next(alarm), Not(alarm)), "alarm flips", 10)
    d = diagnose(game(sys_init=(on,), sys_safety=(stay, flip)))
    assert d.message == "System transition relation is unsatisfiable."
    keep_on = c(Implies(alarm, Next(alarm)), "If you were activating alarm then do alarm", 11)
    turn_off = c(
        Implies(alarm, Not(Next(alarm))), "If you were activating alarm then do not alarm", 12
    )
    d = diagnose(game(sys_init=(on,), sys_safety=(keep_on, turn_off)))
    assert d.message == "System initial condition inconsistent with transition relation."
    assert d.cause == "init_trans"


def test_multi_step_unsatisfiability_core_drops_innocent_sentences() -> None:
    # LTLMoP's "multi-step unsatisfiability" case of unsynth_simple.spec
    a = c(Implies(alarm, Not(Next(alarm))), "If you activated alarm then do not alarm", 1)
    b = c(Implies(alarm, Next(alarm)), "If you activated alarm then do alarm", 2)
    d_ = c(Implies(Not(alarm), Next(alarm)), "If you did not activate alarm then do alarm", 3)
    innocent = c(Implies(Next(fire), Next(alarm)), "If you are sensing fire then do alarm", 4)
    d = diagnose(game(sys_safety=(a, innocent, b, d_)))
    assert d.kind == "unsatisfiable"
    assert d.message == "System transition relation is unsatisfiable."
    assert d.core == (a, b, d_)


def test_environment_safety_unsatisfiable_makes_the_strategy_vacuous() -> None:
    both = c(And((Next(fire), Not(Next(fire)))), "Always fire and not fire", 1)
    g = game(env_safety=(both,))
    assert solve(g).realizable
    d = diagnose(g)
    assert (d.kind, d.agent, d.message) == (
        "unsatisfiable",
        "environment",
        "Environment transition relation is unsatisfiable.",
    )


def test_environment_goal_inconsistent_with_its_safety() -> None:
    never = c(Not(Next(fire)), "Always not fire", 1)
    often = c(fire, "Infinitely often fire", 2)
    d = diagnose(game(env_safety=(never,), env_liveness=(often,)))
    assert d.message == "Environment highlighted goal(s) inconsistent with transition relation: 0"
    assert d.core == (never, often)


def test_environment_goal_the_system_can_prevent() -> None:
    forced = c(Implies(alarm, Next(fire)), "If you were activating alarm then fire", 1)
    calm = c(Not(fire), "Infinitely often not fire", 2)
    d = diagnose(game(env_safety=(forced,), env_liveness=(calm,), sys_liveness=(VISIT_TRUE,)))
    assert (d.kind, d.agent, d.cause) == ("unrealizable", "environment", "livelock")
    assert d.message == "Environment highlighted goal(s) unrealizable: 0"
    assert d.core == (forced, calm)


def test_realizable_specification() -> None:
    d = diagnose(game(sys_safety=(c(Iff(Next(alarm), Next(fire)), "alarm iff fire", 1),)))
    assert d.ok
    assert d.kind == "realizable"
    assert d.message == "Specification is realizable."
    assert d.core == ()


def test_generated_constraints_are_never_in_the_core() -> None:
    topo = Conjunct(Not(Next(alarm)), Origin("topology", text="generated"))
    d = diagnose(game(sys_safety=(topo, ALARM_ON_FIRE), sys_liveness=(VISIT_TRUE,)))
    assert d.cause == "deadlock"
    assert d.core == (ALARM_ON_FIRE,)


def test_diagnosis_renders_the_users_sentences() -> None:
    d = diagnose(game(sys_safety=(QUIET_ON_FIRE,), sys_liveness=(VISIT_ALARM,)))
    console = Console(file=io.StringIO(), width=120, color_system=None)
    console.print(d)
    assert console.file.getvalue() == (  # type: ignore[attr-defined]
        "System highlighted goal(s) unrealizable: 0\n"
        "  (unrealizable: the environment can keep the robot from ever reaching the goal again "
        "(livelock))\n"
        "Smallest failing set of sentences:\n"
        '  a.spec:3 "If you are sensing fire then do not alarm"\n'
        '  a.spec:4 "Infinitely often alarm"\n'
    )


def test_counterstrategy_of_a_deadlock_ends_without_successors() -> None:
    aut = counterstrategy(game(sys_safety=(ALWAYS_QUIET, ALARM_ON_FIRE)))
    assert aut.meta["kind"] == "counterstrategy"
    assert aut.initial
    assert all(not s.successors for s in aut.states.values())
    assert "With no successors." in to_aut_text(aut)


def test_counterstrategy_of_a_livelock_keeps_the_goal_away() -> None:
    aut = counterstrategy(game(sys_safety=(QUIET_ON_FIRE,), sys_liveness=(VISIT_ALARM,)))
    reachable = {s for st in aut.states.values() for s in st.successors} | set(aut.initial)
    assert all(isinstance(aut.states[s], CounterAutState) for s in reachable)
    after_first = {s for st in aut.states.values() for s in st.successors}
    assert after_first
    assert all(
        aut.states[s].inputs["fire"] and not aut.states[s].outputs["alarm"] for s in after_first
    )
    assert to_aut_text(aut).startswith("State 0 with rank (0,0) -> <fire:0, alarm:0>\n")


def test_counterstrategy_of_a_realizable_game_is_empty() -> None:
    assert len(counterstrategy(game(sys_liveness=(VISIT_ALARM,)))) == 0


# -- the replay ---------------------------------------------------------------------------------


def scripted(*lines: str) -> tuple[Callable[[str], str], list[str]]:
    asked: list[str] = []
    feed: Iterator[str] = iter(lines)

    def read(prompt: str) -> str:
        try:
            line = next(feed)
        except StopIteration:
            raise EOFError from None
        asked.append(prompt + line)
        return line

    return read, asked


def replay(g: GR1Game, *lines: str) -> tuple[int, str]:
    read, _ = scripted(*lines)
    console = Console(file=io.StringIO(), width=200, color_system=None)
    code = explain(g, console=console, read=read)
    return code, console.file.getvalue()  # type: ignore[attr-defined]


def test_replay_of_a_deadlock_ends_in_checkmate() -> None:
    code, out = replay(game(sys_safety=(ALWAYS_QUIET, ALARM_ON_FIRE)))
    assert code == 3
    assert out.splitlines()[-4:] == [
        "Your goal: keep every safety sentence",
        "Start: sensors fire=0; robot alarm=0",
        "Environment: fire=1",
        "Checkmate: no possible system moves.",
    ]


def test_replay_refuses_moves_that_break_a_sentence() -> None:
    g = game(sys_safety=(QUIET_ON_FIRE,), sys_liveness=(VISIT_ALARM,))
    code, out = replay(g, "alarm=1", "smoke=1", "fire=0", "alarm=2", "moves", "", "quit")
    assert code == 3
    lines = out.splitlines()
    start = lines.index('Your goal: a.spec:4 "Infinitely often alarm"')
    assert lines[start + 1 :] == [
        "Start: sensors fire=0; robot alarm=0",
        "Environment: fire=1",
        'Invalid move because it violates: a.spec:3 "If you are sensing fire then do not alarm"',
        "Invalid input: unknown proposition 'smoke'",
        "Invalid input: 'fire' is a sensor: the environment sets it",
        "Invalid input: value of 'alarm' must be 0 or 1, not '2'",
        "Type the robot's next values, e.g. 'region=p3 attack=1' (unnamed propositions keep their "
        "values; an empty line changes nothing); 'moves' lists allowed moves; 'quit' ends.",
        "Allowed moves: alarm=0",
        "Robot: alarm=0",
        "Environment: fire=1",
        "Replay ended.",
    ]


def test_replay_of_a_realizable_game_has_nothing_to_play() -> None:
    code, out = replay(game(sys_liveness=(VISIT_ALARM,)))
    assert code == 0
    assert "there is no counterstrategy to replay" in out


ENC = RegionEncoding(("r1", "r2", "r3"), ("bit0", "bit1"))


def test_replay_with_regions_suggests_region_names() -> None:
    b0, b1 = Var("bit0"), Var("bit1")
    person = Var("person")

    def at(i: int, nxt: bool = False) -> And:
        hi, lo = (Next(b0), Next(b1)) if nxt else (b0, b1)
        return And((hi if i & 2 else Not(hi), lo if i & 1 else Not(lo)))

    g = GR1Game(
        env_vars=("person",),
        sys_vars=("bit0", "bit1"),
        sys_init=(Conjunct(at(0), Origin("sentence", "r.spec", 1, "Robot starts in r1")),),
        sys_safety=(
            Conjunct(Not(And((Next(b0), Next(b1)))), Origin("region", text="valid region")),
            Conjunct(
                Implies(Next(person), Not(at(2, True))),
                Origin("sentence", "r.spec", 2, "If you are sensing person then do not r3"),
            ),
        ),
        sys_liveness=(Conjunct(at(2), Origin("sentence", "r.spec", 3, "Visit r3")),),
        region_encoding=ENC,
    )
    read, _ = scripted("region=r33", "region=r3", "region=r2")
    console = Console(file=io.StringIO(), width=200, color_system=None)
    assert explain(g, console=console, read=read) == 3
    out = console.file.getvalue()  # type: ignore[attr-defined]
    assert "Invalid input: unknown region 'r33' (did you mean 'r3'?)" in out
    assert (
        'Invalid move because it violates: r.spec:2 "If you are sensing person then do not r3"'
        in out
    )
    assert "Robot: region=r2" in out


@pytest.mark.parametrize("semantics", ["standard", "robotics"])
def test_counterstrategy_wins_exactly_where_the_system_loses(semantics: str) -> None:
    from fprimepy.synth.diagnosis import compute_counterstrategy
    from fprimepy.synth.diagnosis.selection import Selection

    g = game(sys_safety=(QUIET_ON_FIRE,), sys_liveness=(VISIT_ALARM,))
    solution = solve(g, semantics=semantics)  # type: ignore[arg-type]
    sel = Selection(g)
    cs = compute_counterstrategy(sel.full, semantics)  # type: ignore[arg-type]
    # compare on the same manager: rebuild the system's winning set there
    from fprimepy.synth.fixpoint import solve_fixpoint

    z = solve_fixpoint(sel.full, early_exit=False).z
    assert cs.winning == ~z
    assert not solution.realizable


def test_goals_that_fail_only_together_are_named_from_the_core() -> None:
    # alarm and no alarm are each reachable, but not both infinitely often when the alarm can
    # never change; the third goal is innocent
    frozen = c(Iff(Next(alarm), alarm), "The alarm never changes", 1)
    on, off = c(alarm, "Infinitely often alarm", 2), c(Not(alarm), "Infinitely often not alarm", 3)
    d = diagnose(game(sys_safety=(frozen,), sys_liveness=(VISIT_TRUE, on, off)))
    assert d.message == "System highlighted goal(s) inconsistent with transition relation: 1 2"
    assert d.goals == (1, 2)
    assert d.core == (frozen, on, off)


def test_initial_values_no_initial_state_matches_standard_semantics() -> None:
    start = c(And((alarm, Not(fire))), "Robot starts with alarm when there is no fire", 1)
    g = game(sys_init=(start,))
    d = diagnose(g, semantics="standard")
    assert (d.kind, d.part, d.cause) == ("unrealizable", "init", "init_unrealizable")
    assert d.core == (start,)
    # with the robotics semantics the initial states are given: fire=0, alarm=1 only
    assert diagnose(g, semantics="robotics").ok
    code, out = replay(g)
    assert code == 3
    assert out.splitlines()[-2:] == [
        "Start: sensors fire=1",
        "Checkmate: no possible initial system state.",
    ]


def test_unknown_semantics_is_an_input_error() -> None:
    from fprimepy.errors import InputError

    with pytest.raises(InputError, match="unknown semantics 'fast'"):
        diagnose(game(), semantics="fast")  # type: ignore[arg-type]
