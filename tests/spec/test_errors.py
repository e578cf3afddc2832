"""Bad specifications: one message each, with the place (file:line:col), exit code 2, no output."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.errors import InputError
from fprimepy.spec import compile_path
from tests.shared import shared_path

HEAD = "Env starts with false\n# a comment line\n"


def _error(make_project: Callable[[str], Path], sentences: str) -> InputError:
    path = make_project(HEAD + sentences)
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    return info.value


def _where(error: InputError) -> tuple[int | None, int | None]:
    assert error.location is not None
    assert error.location.file is not None and error.location.file.endswith("spec.txt")
    return error.location.line, error.location.col


def test_syntax_error_points_at_the_unexpected_word_with_a_caret(
    make_project: Callable[[str], Path],
) -> None:
    error = _error(make_project, "Visit r1 r2\n")
    assert _where(error) == (3, 10)
    assert error.message.startswith("unexpected 'r2': not a sentence of the structured English")
    assert error.context().splitlines()[1:] == ["Visit r1 r2", "         ^"]
    assert str(error).endswith("spec.txt:3:10: " + error.message)


def test_sentence_that_ends_too_early(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Do radio if and only if\n")
    assert _where(error) == (3, 24)
    assert error.message.startswith("the sentence ends too early")


def test_unknown_proposition_suggests_closest_name(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Do radoi\n")
    assert _where(error) == (3, 4)
    assert error.message == "unknown proposition 'radoi'; did you mean 'radio'?"


def test_mixing_sensor_and_robot_propositions_in_a_safety_is_an_error(
    make_project: Callable[[str], Path],
) -> None:
    error = _error(make_project, "Always person and radio\n")
    assert _where(error) == (3, 19)
    assert error.message.startswith(
        "a safety sentence may not mix sensor propositions (person) and robot propositions (radio)"
    )


def test_any_in_a_safety_requirement_is_an_error(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Group rooms is r1, r2\nAlways not any rooms\n")
    assert _where(error) == (4, 12)
    assert error.message.startswith("'any rooms' cannot be used in a safety requirement")


def test_undefined_group_suggests_a_defined_one(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Group rooms is r1, r2\nVisit all roomz\n")
    assert _where(error) == (4, 11)
    assert error.message == (
        "no group named 'roomz' is defined before this line (write 'Group roomz is ...' first); "
        "did you mean 'rooms'?"
    )


def test_group_used_before_its_definition_is_undefined(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Visit all rooms\nGroup rooms is r1, r2\n")
    assert _where(error) == (3, 11)
    assert error.message.startswith("no group named 'rooms' is defined before this line")


def test_memory_proposition_that_is_a_sensor_is_an_error(
    make_project: Callable[[str], Path],
) -> None:
    error = _error(make_project, "person is set on radio and reset on false\n")
    assert _where(error) == (3, 1)
    assert error.message == (
        "'person' is a sensor: only actions and customs can be set, reset or toggled"
    )


def test_region_missing_from_the_map(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "If you are in r4 then do radio\n")
    assert _where(error) == (3, 15)
    assert error.message == "region 'r4' is not in the map map.yaml (its regions: r1, r2, r3)"
    error = _error(make_project, "Robot starts in r22\n")
    assert _where(error) == (3, 17)
    assert error.message == "region 'r22' is not in the map map.yaml; did you mean 'r2'?"


def test_stay_there_cannot_be_an_if_and_only_if(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Stay there if and only if you are sensing fire\n")
    assert _where(error) == (3, 1)
    assert error.message == "'if and only if' cannot be combined with 'stay there'"


def test_edge_in_liveness_is_an_error(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "If start of fire then visit r1\n")
    assert _where(error) == (3, 4)
    assert error.message.startswith("'start of' cannot be used in a liveness requirement")


def test_cli_exit_code_2_and_nothing_written(
    make_project: Callable[[str], Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = make_project(HEAD + "Do radoi\n")
    out = tmp_path / "out.slugsin"
    assert main(["spec", "compile", str(path), "--format", "slugsin", "-o", str(out)]) == 2
    assert not out.exists()
    err = capsys.readouterr().err
    assert err.splitlines() == [
        f"error: {tmp_path / 'spec.txt'}:3:4: unknown proposition 'radoi'; did you mean 'radio'?",
        "Do radoi",
        "   ^",
    ]
    assert main(["spec", "check", str(path)]) == 2


def test_proposition_named_like_a_keyword_is_refused(make_project: Callable[..., Path]) -> None:
    project = "name: k\nsensors: [visit]\nmap: map.yaml\nspecification: spec.txt\n"
    path = make_project("Visit r1\n", project)
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    assert info.value.message == "the sensor 'visit' is a keyword of structured English; rename it"


def test_proposition_named_like_a_region_is_refused(make_project: Callable[..., Path]) -> None:
    project = "name: k\nactions: [r2]\nmap: map.yaml\nspecification: spec.txt\n"
    path = make_project("Visit r1\n", project)
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    assert info.value.message == "'r2' is both an action and a region of the map; rename one"


@pytest.mark.usefixtures("corpus")
def test_disabled_proposition_says_it_is_disabled(tmp_path: Path) -> None:
    source = shared_path("corpus/ltlmop/unsynth/unsynth_simple.spec").read_text()
    spec = tmp_path / "u.spec"
    spec.write_text(
        source.replace(
            "RegionFile: # Relative path of region description file\n../firefighting/",
            f"RegionFile: # Relative path of region description file\n{shared_path('corpus/ltlmop/firefighting')}/",
        ).replace("Always porch", "Always not person")
    )
    with pytest.raises(InputError) as info:
        compile_path(str(spec))
    assert (
        info.value.message
        == "'person' is disabled in the project ('person, 0'): enable it to use it"
    )


@pytest.mark.usefixtures("corpus")
def test_obstacle_is_not_a_region_the_robot_can_be_in(tmp_path: Path) -> None:
    source = shared_path("corpus/ltlmop/firefighting/firefighting.spec").read_text()
    (tmp_path / "floorplan.regions").write_text(
        shared_path("corpus/ltlmop/firefighting/floorplan.regions").read_text()
    )
    spec = tmp_path / "ff.spec"
    spec.write_text(source.replace("Robot starts in porch with false", "Robot starts in wall1"))
    with pytest.raises(InputError) as info:
        compile_path(str(spec))
    assert info.value.location is not None
    assert (info.value.location.line, info.value.location.col) == (51, 17)
    assert info.value.message == (
        "'wall1' is an obstacle or the boundary of the map, not a region the robot can be in"
    )


def test_slurp_words_get_a_structured_english_hint(make_project: Callable[[str], Path]) -> None:
    error = _error(make_project, "Avoid r1\n")
    assert _where(error) == (3, 7)
    assert error.message.endswith("('Avoid' is not structured English: write 'always not X')")
