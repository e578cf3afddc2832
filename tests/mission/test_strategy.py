"""Algorithms 3-1 and 3-2: successor choice and the actions of a transition."""

from __future__ import annotations

import random

from fprimepy.components.mission.strategy import (
    closest_state,
    initial_state,
    next_state,
    transition_actions,
)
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
