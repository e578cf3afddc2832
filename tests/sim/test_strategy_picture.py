"""The strategy picture speaks the mission's words: regions, goal sentences, verify's count."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.demos import SPECS
from fprimepy.logic import Automaton, AutState, PlaceNames
from fprimepy.pipeline import compile_mission, goal_sentences, synthesize_mission
from fprimepy.sim.render import GOAL_LABEL_WIDTH, goal_label, strategy_caption, strategy_counts
from fprimepy.sim.strategy_picture import write_strategy_pictures
from tests.shared import shared_path

FIREFIGHTING = shared_path("corpus/ltlmop/firefighting/firefighting.spec")
PNG = b"\x89PNG\r\n\x1a\n"


def _loop() -> Automaton:
    states = {
        0: AutState(0, {"go": False}, {"beep": False}, 0, (0, 1)),
        1: AutState(1, {"go": True}, {"beep": True}, 1, (0, 1)),
    }
    return Automaton(("go",), ("beep",), states, (0,))


def test_transitions_are_counted_as_verify_counts_them_self_loops_included() -> None:
    assert strategy_counts(_loop()) == (2, 4, 2)
    assert strategy_caption(_loop(), "loop strategy") == (
        "loop strategy: 2 states, 4 transitions, as fprimepy verify counts them "
        "(every successor of every state; 2 of them ↺: the state may stay)"
    )


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize(
    "spec", [FIREFIGHTING, SPECS / "rescap" / "rescap.yaml"], ids=["firefighting", "rescap"]
)
def test_the_picture_counts_the_transitions_verify_counts(spec: Path) -> None:
    mission = synthesize_mission(compile_mission(spec))
    assert mission.report is not None and mission.report.ok
    assert isinstance(mission.strategy, Automaton)  # small: auto keeps it explicit
    states, transitions, loops = strategy_counts(mission.strategy)
    # before, the picture counted the transitions between two different states (rescap: 349)
    assert (states, transitions) == (mission.report.states, mission.report.transitions)
    assert f"{transitions} transitions, as fprimepy verify counts them" in strategy_caption(
        mission.strategy, "s"
    )
    assert loops > 0


@pytest.mark.usefixtures("corpus")
def test_goals_are_labelled_with_their_sentences() -> None:
    goals = goal_sentences(compile_mission(FIREFIGHTING))
    sentence = (
        "line 71: If you are not activating carrying_item and you are not activating radio then "
        "visit all rooms"
    )
    assert goals == (
        f"{sentence} (living)",
        f"{sentence} (bedroom)",
        f"{sentence} (deck)",
        f"{sentence} (kitchen)",
        f"{sentence} (dining)",
        "line 72: if you are activating carrying_item and you are not activating radio then "
        "visit porch",
    )
    # the legend keeps the start and the end of a long sentence
    assert goal_label(0, goals) == (
        "goal 0: line 71: If you are not act…radio then visit all rooms (living)"
    )
    assert len(goal_label(0, goals)) <= GOAL_LABEL_WIDTH
    assert goal_label(6, goals) == "goal 6"  # unknown: the rank alone


def test_goal_sentences_of_a_mission_without_goals_and_of_a_plain_one() -> None:
    rescar = goal_sentences(compile_mission(SPECS / "rescar" / "rescar.yaml"))
    assert all(text.startswith("line ") for text in rescar)
    assert goal_label(0, ("line 4: Visit porch",)) == "goal 0: line 4: Visit porch"


def test_the_pictures_name_regions_and_goals(tmp_path: Path) -> None:
    compiled = compile_mission(SPECS / "rescap" / "rescap.yaml")
    assert compiled.decomposition is not None
    places = PlaceNames(compiled.decomposition.mapping)
    # up is cut into pieces that lie in no other region: the piece matters; left's two pieces
    # are told apart by the no-fly zone that covers one of them
    assert compiled.decomposition.mapping["up"] == ("p3", "p4", "p5", "p6")
    assert [places.name(p) for p in ("p3", "p6", "p1", "p2")] == [
        "up (p3)",
        "up/nofly",
        "left",
        "left/nofly",
    ]
    aut = synthesize_mission(compiled, verify_strategy=False).strategy
    assert isinstance(aut, Automaton)
    points = {p.name: p.point for p in compiled.decomposition.pieces}
    goals = goal_sentences(compiled)
    dot, png = write_strategy_pictures(aut, tmp_path, "ResCap", points, places=places, goals=goals)
    assert png.read_bytes()[:8] == PNG
    text = dot.read_text(encoding="utf-8")
    assert '  s0 [label="0\\n@left\\ngoal 0", penwidth=2];' in text
    assert "goal 0: line 11: If you are not activating attack_mode" in text
    assert "visit all areas; (left)\\l" in text
