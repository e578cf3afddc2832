"""LTLMoP's ``.spec`` project file: reading, writing, and reading what was written."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.formats.ltlmop_spec import (
    LtlmopSpec,
    parse_spec_text,
    read_spec_file,
    spec_to_text,
    write_spec_file,
)
from tests.shared import shared_glob, shared_path

CORPUS = shared_path("corpus/ltlmop")
FIREFIGHTING = CORPUS / "firefighting" / "firefighting.spec"
SPECS = shared_glob("corpus/ltlmop", "*/*.spec")


@pytest.mark.usefixtures("corpus")
def test_spec_file_sections_options_and_enabled_propositions() -> None:
    spec = read_spec_file(FIREFIGHTING)
    assert spec.sensors == (("fire", False), ("person", True), ("hazardous_item", True))
    assert spec.enabled_actions == ("pick_up", "drop", "radio")
    assert spec.customs == ("carrying_item",)
    assert spec.option("parser") == "structured"
    assert spec.flag("decompose") and spec.flag("convexify") and not spec.flag("fastslow")
    assert spec.flag("use_region_bit_encoding")
    assert spec.region_path == CORPUS / "firefighting" / "floorplan.regions"
    assert spec.region_mapping["living"] == ("p4",)
    assert spec.region_mapping["others"] == ()
    assert spec.config_name == "Basic Simulation"


@pytest.mark.usefixtures("corpus")
def test_spec_text_keeps_the_line_numbers_of_the_file() -> None:
    spec = read_spec_file(FIREFIGHTING)
    lines = FIREFIGHTING.read_text().splitlines()
    for number, text in spec.spec_lines:
        assert lines[number - 1] == text
    assert (50, "Env starts with false") in spec.spec_lines


def test_a_bad_proposition_line_names_its_line() -> None:
    text = "Sensors: # ...\nfire, 2\n"
    with pytest.raises(InputError) as info:
        parse_spec_text(text, "bad.spec")
    assert str(info.value).startswith("bad.spec:2:1: a proposition line is")


def _contents(spec: LtlmopSpec) -> LtlmopSpec:
    """``spec`` without what moves when it is written again: the path and the line numbers."""
    lines = tuple((0, text) for _, text in spec.spec_lines)
    return dataclasses.replace(spec, path=Path("x.spec"), spec_lines=lines)


def test_a_small_spec_reads_back_as_written(tmp_path: Path) -> None:
    spec = LtlmopSpec(
        path=tmp_path / "small.spec",
        sensors=(("person", True), ("fire", False)),
        actions=(("radio", True),),
        customs=("carrying",),
        options={"parser": "structured", "decompose": "True"},
        region_file="map.regions",
        region_mapping={"r1": ("p1", "p2"), "others": ()},
        spec_lines=((1, "# start"), (2, "Env starts with false"), (3, ""), (4, "Visit r1")),
        config_name="Basic Simulation",
        extra={"Notes": ("one", "two")},
    )
    path = write_spec_file(spec, tmp_path / "small.spec")
    back = read_spec_file(path)
    assert _contents(back) == _contents(spec)
    assert back.region_path == tmp_path / "map.regions"


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("path", SPECS, ids=[p.name for p in SPECS])
def test_a_corpus_spec_reads_back_as_written(path: Path, tmp_path: Path) -> None:
    spec = read_spec_file(path)
    back = read_spec_file(write_spec_file(spec, tmp_path / path.name))
    assert _contents(back) == _contents(spec)
    assert spec_to_text(back) == spec_to_text(dataclasses.replace(spec, path=back.path))
