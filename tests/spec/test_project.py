"""Loading projects: LTLMoP .spec files, native YAML projects, GR(1) YAML, raw LTL mode."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.logic.formula import Iff, Implies, Next, Not, Var, evaluate
from fprimepy.spec import Action, compile_path, load_project, project_to_yaml
from tests.shared import shared_path

CORPUS = shared_path("corpus/ltlmop")
FIREFIGHTING = CORPUS / "firefighting" / "firefighting.spec"


@pytest.mark.usefixtures("corpus")
def test_spec_project_uses_enabled_propositions_and_ltlmop_semantics() -> None:
    project = load_project(FIREFIGHTING)
    assert project.sensors == ("person", "hazardous_item")
    assert project.actions == (Action("pick_up"), Action("drop"), Action("radio"))
    assert project.disabled == ("fire", "extinguish")
    assert project.options.semantics == "robotics"
    assert project.options.region_encoding == "binary"


@pytest.mark.usefixtures("corpus")
def test_relative_region_file_resolves_next_to_the_spec() -> None:
    project = load_project(CORPUS / "unsynth" / "unsynth_counter.spec")
    assert project.map_path is not None
    assert project.map_path.resolve() == (CORPUS / "firefighting" / "floorplan.regions").resolve()


def test_native_project_action_kinds_and_defaults(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text(
        "name: demo\n"
        "sensors: [enemy]\n"
        "actions:\n"
        "  - attack: async_uninterruptible\n"
        "  - {name: take_photo, kind: sync}\n"
        "  - patrol\n"
        "specification: |\n"
        "  Env starts with false\n"
        "  Do patrol if and only if you are sensing enemy\n"
    )
    project = load_project(path)
    assert project.actions == (
        Action("attack", "async_uninterruptible"),
        Action("take_photo", "sync"),
        Action("patrol", "async_interruptible"),
    )
    assert project.options.parser == "structured"
    assert project.source.lines == (
        (8, "  Env starts with false"),
        (9, "  Do patrol if and only if you are sensing enemy"),
    )


def test_inline_sentences_report_errors_at_their_place_in_the_project_file(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text(
        "name: demo\nsensors: [enemy]\nactions: [patrol]\nspecification: |\n"
        "  Env starts with false\n  Do patorl\n"
    )
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    assert info.value.location is not None
    assert (info.value.location.file, info.value.location.line, info.value.location.col) == (
        str(path),
        6,
        6,
    )
    assert info.value.message == "unknown proposition 'patorl'; did you mean 'patrol'?"


def test_unknown_action_kind_is_an_error_at_its_key(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("name: demo\nactions:\n  - attack: fast\n")
    with pytest.raises(InputError) as info:
        load_project(path)
    assert info.value.location is not None and info.value.location.line == 3
    assert "unknown kind 'fast'" in info.value.message


def test_unknown_project_key_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("name: demo\nsensor: [a]\n")
    with pytest.raises(InputError, match="unknown key 'sensor'"):
        load_project(path)


def test_gr1_yaml_gives_the_six_parts(tmp_path: Path) -> None:
    path = tmp_path / "g.yaml"
    path.write_text(
        "name: toggle\n"
        "inputs: [req]\n"
        "outputs: [grant]\n"
        "env_init: '!req'\n"
        "sys_init: '!grant'\n"
        "sys_safety:\n"
        "  - \"req' -> grant'\"\n"
        "  - next(grant) -> !req\n"
        "env_liveness: ['!req']\n"
        "sys_liveness: [grant]\n"
    )
    game = compile_path(str(path)).game
    assert game.env_vars == ("req",) and game.sys_vars == ("grant",)
    assert [c.formula for c in game.sys_safety] == [
        Implies(Next(Var("req")), Next(Var("grant"))),
        Implies(Next(Var("grant")), Not(Var("req"))),
    ]
    assert [c.origin.line for c in game.sys_safety] == [7, 8]
    assert [c.formula for c in game.env_liveness] == [Not(Var("req"))]


def test_gr1_yaml_errors_point_into_the_file(tmp_path: Path) -> None:
    path = tmp_path / "g.yaml"
    path.write_text("inputs: [req]\noutputs: [grant]\nsys_safety:\n  - req' -> grnt'\n")
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    assert info.value.location is not None
    assert (info.value.location.line, info.value.location.col) == (4, 13)
    assert info.value.message == "unknown proposition 'grnt'; did you mean 'grant'?"


def test_gr1_yaml_rejects_next_in_liveness(tmp_path: Path) -> None:
    path = tmp_path / "g.yaml"
    path.write_text('inputs: [req]\noutputs: [grant]\nsys_liveness: ["grant\'"]\n')
    with pytest.raises(InputError, match="'next' cannot be used in sys liveness"):
        compile_path(str(path))


@pytest.mark.usefixtures("corpus")
def test_raw_ltl_mode_splits_assumptions_and_guarantees() -> None:
    compiled = compile_path(str(CORPUS / "ltlworkshop" / "patrol.spec"))
    game = compiled.game
    user = [c for c in game.sys_liveness if c.origin.kind == "sentence"]
    assert [c.origin.text for c in user] == ["[]<>(deck)", "[]<>(living)"]
    assert compiled.decomposition is not None
    enc = game.region_encoding
    assert enc is not None
    (deck,) = compiled.decomposition.mapping["deck"]
    deck_code = enc.valuation_of(deck)
    assert {name for name, value in deck_code.items()} == set(enc.bits)
    assert evaluate(user[0].formula, dict(deck_code))
    assert not evaluate(user[1].formula, dict(deck_code))


def test_raw_ltl_lines_above_the_dashes_are_assumptions(make_project: Callable[..., Path]) -> None:
    project = (
        "name: raw\nsensors: [person]\nactions: [radio]\nmap: map.yaml\nspecification: spec.txt\n"
        "options: {parser: ltl}\n"
    )
    path = make_project(
        "[]<>(!e.person)\n----\n[](next(e.person) <-> next(s.radio))\n[]<>(r3)\n", project
    )
    game = compile_path(str(path)).game
    assert [c.formula for c in game.env_liveness] == [Not(Var("person"))]
    user = [c.formula for c in game.sys_safety if c.origin.kind == "sentence"]
    assert user == [Iff(Next(Var("person")), Next(Var("radio")))]
    assert [c.origin.line for c in game.sys_liveness] == [4]


@pytest.mark.usefixtures("corpus")
def test_project_to_yaml_round_trips(tmp_path: Path) -> None:
    project = load_project(FIREFIGHTING)
    path = tmp_path / "ff.yaml"
    path.write_text(project_to_yaml(project, map_file=str(project.map_path)))
    again = load_project(path)
    assert again.sensors == project.sensors
    assert again.actions == project.actions
    assert again.customs == project.customs
    assert again.options == project.options
    assert [t.strip() for _, t in again.source.lines] == [
        t.strip() for _, t in project.source.lines
    ]
    original, converted = compile_path(str(FIREFIGHTING)).game, compile_path(str(path)).game
    for part in (
        "env_init",
        "sys_init",
        "env_safety",
        "sys_safety",
        "env_liveness",
        "sys_liveness",
    ):
        assert [c.formula for c in converted.part(part)] == [c.formula for c in original.part(part)]


def test_nested_next_is_not_gr1(tmp_path: Path) -> None:
    path = tmp_path / "g.yaml"
    path.write_text("inputs: [req]\noutputs: [grant]\nsys_safety: ['next(next(grant))']\n")
    with pytest.raises(InputError, match="'next' inside 'next' is not GR"):
        compile_path(str(path))


def test_environment_cannot_constrain_the_next_robot_value(tmp_path: Path) -> None:
    path = tmp_path / "g.yaml"
    path.write_text("inputs: [req]\noutputs: [grant]\nenv_safety: [\"grant' -> req'\"]\n")
    with pytest.raises(InputError, match="cannot constrain the robot's next value"):
        compile_path(str(path))


def test_project_renders_with_rich() -> None:
    import io

    from rich.console import Console
    from rich.pretty import Pretty

    console = Console(file=io.StringIO(), width=100, color_system=None)
    console.print(
        Pretty(load_project(Path(__file__).parents[2] / "specs" / "rescap" / "rescap.yaml"))
    )
    text = console.file.getvalue()  # type: ignore[attr-defined]
    assert text.startswith("Project(\n    'rescap',\n    sensors=('enemy', 'ground_casualty'),")
    assert "'attack (async_uninterruptible)'" in text
    assert "sentences=11," in text


def test_missing_specification_file_is_an_error_at_its_key(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("name: demo\nsensors: [a]\nspecification: nothere.txt\n")
    with pytest.raises(InputError) as info:
        load_project(path)
    assert info.value.message == "no such specification file 'nothere.txt'"
    assert info.value.location is not None
    assert (info.value.location.line, info.value.location.col) == (3, 16)
