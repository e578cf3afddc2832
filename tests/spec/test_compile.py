"""Compiling whole projects: locatives on a real map, encodings, options, the rich summary."""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path

import pytest
from rich.console import Console

from fprimepy.errors import InputError
from fprimepy.spec import compile_path
from tests.shared import shared_path
from tests.spec.speckit import compile_text

LOCATIVE_PROJECT = """\
name: small
sensors: [person]
actions: [radio]
map: map.yaml
specification: spec.txt
"""


def test_near_within_and_between_add_regions_before_decomposition(
    make_project: Callable[..., Path],
) -> None:
    path = make_project(
        "Always not near r1\nIf you are sensing person then visit within 20 of r3\n"
        "Visit between r1 and r3\n",
        LOCATIVE_PROJECT,
    )
    compiled = compile_path(str(path))
    assert compiled.decomposition is not None
    mapping = compiled.decomposition.mapping
    assert {"near$r1$50", "near$r3$20", "between$r1$and$r3$"} <= set(mapping)
    # between r1 and r3 is r2 here (the hull of r1 and r3 minus both)
    assert set(mapping["between$r1$and$r3$"]) == set(mapping["r2"])
    assert len([c for c in compiled.game.sys_liveness if c.origin.kind == "sentence"]) == 2


def test_locatives_need_decomposition(make_project: Callable[..., Path]) -> None:
    path = make_project("Always not near r1\n", LOCATIVE_PROJECT + "options: {decompose: false}\n")
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    assert info.value.message == "locative phrases (near, within, between) need 'decompose: true'"
    assert info.value.location is not None and info.value.location.col == 12


def test_locative_of_an_unknown_region_points_at_the_phrase(
    make_project: Callable[..., Path],
) -> None:
    path = make_project("Always not near r9\n", LOCATIVE_PROJECT)
    with pytest.raises(InputError) as info:
        compile_path(str(path))
    assert info.value.location is not None
    assert (info.value.location.line, info.value.location.col) == (1, 12)
    assert "r9" in info.value.message


def test_onehot_option_from_the_project(make_project: Callable[..., Path]) -> None:
    path = make_project("Visit r2\n", LOCATIVE_PROJECT + "options: {region_encoding: onehot}\n")
    game = compile_path(str(path)).game
    assert game.region_encoding is not None
    assert game.region_encoding.scheme == "onehot"
    assert game.region_encoding.bits == game.region_encoding.regions


@pytest.mark.usefixtures("corpus")
def test_spec_without_bit_encoding_is_onehot(tmp_path: Path) -> None:
    source = shared_path("corpus/ltlmop/firefighting/firefighting.spec").read_text()
    (tmp_path / "floorplan.regions").write_text(
        shared_path("corpus/ltlmop/firefighting/floorplan.regions").read_text()
    )
    spec = tmp_path / "ff.spec"
    spec.write_text(
        source.replace("use_region_bit_encoding: True", "use_region_bit_encoding: False")
    )
    game = compile_path(str(spec)).game
    assert game.region_encoding is not None and game.region_encoding.scheme == "onehot"


@pytest.mark.usefixtures("corpus")
def test_slurp_parser_is_refused_with_a_reason(tmp_path: Path) -> None:
    source = shared_path("corpus/ltlmop/firefighting/firefighting.spec").read_text()
    spec = tmp_path / "s.spec"
    spec.write_text(source.replace("parser: structured", "parser: slurp"))
    with pytest.raises(InputError, match="slurp parser needs LTLMoP's remote"):
        compile_path(str(spec))


SUMMARY = """\
                               test: propositions
 kind              ┃ names
━━━━━━━━━━━━━━━━━━━╇━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━━
 sensors           │ person, fire
 actions           │ pick_up (async_interruptible), radio (async_interruptible)
 customs           │ carrying
 regions           │ r1, r2, r3, r4, r5
 pieces            │ r1, r2, r3, r4, r5
 encoding (binary) │ bit0, bit1, bit2
          conjuncts per part
 part         ┃ sentences ┃ generated
━━━━━━━━━━━━━━╇━━━━━━━━━━━╇━━━━━━━━━━━
 env_init     │         1 │         0
 sys_init     │         0 │         1
 env_safety   │         0 │         0
 sys_safety   │         1 │         6
 env_liveness │         0 │         0
 sys_liveness │         1 │         0
test.txt: warning: these propositions seem to be unused: pick_up, carrying
"""


def test_summary_renders_with_rich() -> None:
    compiled = compile_text(
        "Env starts with false\nVisit r1\nDo radio if and only if you are sensing fire"
    )
    console = Console(file=io.StringIO(), width=80, color_system=None)
    console.print(compiled)
    output = console.file.getvalue()  # type: ignore[attr-defined]
    assert [line.rstrip() for line in output.splitlines()] == SUMMARY.splitlines()
