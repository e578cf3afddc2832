"""Algorithms 3-1 and 3-2: successor choice and the actions of a transition."""

from __future__ import annotations

import random

from fprimepy.components.mission.strategy import (
    closest_state,
    find_gap,
    initial_state,
    next_state,
    transition_actions,
)
from fprimepy.logic import Automaton, AutState, Implies, Next, Not, Var
from tests.mission.parts import patrol


def test_next_state_matches_the_sensed_values() -> None:
    aut = patrol()
    assert next_state(aut, 0, {"enemy": False}) == 1
    assert next_state(aut, 0, {"enemy": True}) == 2


def test_deterministic_choice_prefers_moving_on_then_the_lowest_id() -> None:
    aut = patrol()
    # from 2 with an enemy, the successors matching are 2 itself only; without, 0
    assert next_state(aut, 2, {"enemy": True}) == 2
    assert next_state(aut, 2, {"enemy": False}) == 0


def test_no_matching_successor_is_none() -> None:
    assert next_state(patrol(strict=True), 1, {"enemy": True}) is None


def test_seeded_random_choice_replays() -> None:
    aut = patrol()
    runs = []
    for _ in range(2):
        rng = random.Random(7)
        runs.append([next_state(aut, 3, {"enemy": True}, rng) for _ in range(5)])
    assert runs[0] == runs[1]


def test_transition_actions_start_what_turns_on_and_stop_what_turns_off() -> None:
    aut = patrol()
    go = transition_actions(aut, 0, 2, ["alarm", "photo"])
    assert (go.start, go.stop, go.region) == (("alarm",), (), "r1")
    back = transition_actions(aut, 2, 0, ["alarm", "photo"])
    assert (back.start, back.stop) == ((), ("alarm",))


def test_initial_and_closest_states() -> None:
    aut = patrol()
    assert initial_state(aut, {"enemy": False}) == 0
    assert initial_state(aut, {"enemy": True}) is None  # the only initial state expects no enemy
    assert closest_state(aut, aut.states[1], {"enemy": True}) == 3


def _with(aut: Automaton, *states: AutState) -> Automaton:
    return Automaton(
        aut.env_vars, aut.sys_vars, {**aut.states, **{s.id: s for s in states}}, aut.initial
    )


def test_a_complete_strategy_has_no_gap() -> None:
    assert find_gap(patrol(), ["enemy"]) is None


def test_a_state_without_successors_or_with_a_dangling_one_is_a_gap() -> None:
    aut = patrol()
    s1 = aut.states[1]
    dead = _with(aut, AutState(1, s1.inputs, s1.outputs, 1, ()))
    assert find_gap(dead, ["enemy"]) == find_gap(dead, [])  # whatever the sensors
    gap = find_gap(dead, ["enemy"])
    assert gap is not None and (gap.state, gap.sensed) == (1, None)
    assert gap.reason == "state #1 has no successor"
    dangling = _with(aut, AutState(1, s1.inputs, s1.outputs, 1, (0, 9)))
    gap = find_gap(dangling, ["enemy"])
    assert gap is not None and gap.reason == "successor #9 of state #1 is not a state"


def test_unmatched_sensed_values_are_a_gap_unless_assumptions_rule_them_out() -> None:
    strict = patrol(strict=True)
    gap = find_gap(strict, ["enemy"])
    assert gap is not None and (gap.state, dict(gap.sensed or {})) == (1, {"enemy": True})
    assert gap.reason == "state #1 has no successor for enemy[1]"
    never_in_r2 = Implies(Var("bit0"), Not(Next(Var("enemy"))))
    assert find_gap(strict, ["enemy"], [never_in_r2]) is None
    unknown = Implies(Var("nowhere"), Not(Next(Var("enemy"))))  # rules nothing out
    assert find_gap(strict, ["enemy"], [unknown]) is not None


def test_a_successor_that_does_not_mention_a_sensor_matches_both_values() -> None:
    aut = patrol(strict=True)
    s0 = aut.states[0]
    blind = AutState(5, {}, s0.outputs, 0, (5,))  # no inputs: any sensed values
    either = _with(aut, AutState(1, aut.states[1].inputs, aut.states[1].outputs, 1, (5,)), blind)
    assert find_gap(either, ["enemy"]) is None
    two = find_gap(either, ["enemy", "smoke"])  # a sensor no state mentions: a wildcard
    assert two is None


def test_sensors_no_state_mentions_are_left_out_when_there_are_too_many() -> None:
    sensors = ["enemy", *(f"s{i}" for i in range(40))]  # 2**41 valuations: too many to try
    gap = find_gap(patrol(strict=True), sensors)
    assert gap is not None and gap.reason == "state #1 has no successor for enemy[1]"
    assert find_gap(patrol(strict=True), sensors, max_sensors=0) is None  # structure only
