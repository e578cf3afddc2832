"""The thesis's missions in ``specs/``: they compile, and the real solver finds them realizable."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy import synth
from fprimepy.spec import compile_path, load_project
from tests.spec.speckit import reference, sentence_conjuncts

SPECS = Path(__file__).resolve().parents[2] / "specs"
PROJECTS = [
    SPECS / name
    for name in (
        "rescap/rescap.yaml",
        "rescar/rescar.yaml",
        "alarm/alarm.yaml",
        "alarm/patrol.yaml",
        "landmine/landmine.yaml",
        "landmine/clearer.yaml",
    )
]

THESIS_SENTENCES = [
    "Env starts with false;",
    "you start in left and !nofly with false;",
    "Do attack if and only if you are sensing enemy and you are not activating attack_mode;",
    "If you are activating attack then stay there;",
    "attack_mode is set on attack and reset on attack_over;",
    "Do attack_over if and only if you are not sensing enemy and you are activating attack_mode;",
    "Do take_photo if and only if you are sensing ground_casualty;",
    "If you are activating take_photo or you were activating take_photo then stay there;",
    "Group areas is left, up, down, right;",
    "If you are not activating attack_mode and you are not activating take_photo then visit all"
    " areas;",
]


def test_rescap_is_thesis_example_4_1() -> None:
    compiled = compile_path(str(SPECS / "rescap" / "rescap.yaml"))
    project = compiled.project
    assert project.sensors == ("enemy", "ground_casualty")
    assert project.action_names == ("attack", "attack_over", "take_photo")
    assert project.customs == ("attack_mode",)
    texts = [s.text for s in compiled.sentences]
    assert texts[:10] == THESIS_SENTENCES
    enc = compiled.game.region_encoding
    assert enc is not None
    assert len(enc.regions) == 12  # thesis table 4-1: twelve pieces
    assert enc.bits == ("bit0", "bit1", "bit2", "bit3")  # thesis: "4 bits"
    goals = [c for c in compiled.game.sys_liveness if c.origin.kind == "sentence"]
    assert len(goals) == 4  # one per area, as in the thesis's φ_g^s


@pytest.mark.parametrize("path", PROJECTS, ids=[f"{p.parent.name}/{p.name}" for p in PROJECTS])
def test_mission_compiles_and_is_realizable(path: Path) -> None:
    compiled = compile_path(str(path))
    assert not compiled.warnings
    assert synth.solve(compiled.game, semantics=compiled.project.options.semantics).realizable


def test_collaboration_signals_of_examples_4_2_4_3_5_1() -> None:
    assert load_project(SPECS / "alarm" / "alarm.yaml").sensors == ("a_find_enemy",)
    assert load_project(SPECS / "landmine" / "clearer.yaml").sensors == ("find_landmine",)
    rescar = load_project(SPECS / "rescar" / "rescar.yaml")
    assert rescar.sensors == ("find_casualty",)
    assert rescar.action_names == ("any_region",)


def test_rescap_formulas_are_those_of_thesis_section_4_1_2() -> None:
    compiled = compile_path(str(SPECS / "rescap" / "rescap.yaml"))
    got = sentence_conjuncts(compiled)
    thesis = [
        "[](next(e.ground_casualty) <-> next(s.take_photo))",
        "[]((s.attack & !s.attack_over) -> next(s.attack_mode))",
        "[](s.attack_over -> !next(s.attack_mode))",
        "[]((s.attack_mode & !s.attack_over) -> next(s.attack_mode))",
        "[]((!s.attack_mode & !s.attack) -> !next(s.attack_mode))",
        "[]((!next(e.enemy) & next(s.attack_mode)) <-> next(s.attack_over))",
        # the thesis prints this one without the negation of attack_mode (a typo)
        "[]((next(e.enemy) & !next(s.attack_mode)) <-> next(s.attack))",
    ]
    for ltl in thesis:
        assert reference("sys_safety", ltl) <= got, ltl
    assert (
        reference("sys_init", "!s.attack & !s.attack_over & !s.take_photo & !s.attack_mode") <= got
    )
