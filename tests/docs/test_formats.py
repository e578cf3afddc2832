"""The example files of ``docs/`` load with the real loaders.

A fenced block whose first line is ``# file: NAME (KIND)`` is a complete file called NAME. The
blocks of one page are saved together into one folder (a project finds its map and its sentences
there), and each is loaded by the loader of its KIND:

=============  ==========================================================================
``project``    :func:`fprimepy.spec.compile_path` (native YAML, GR(1) YAML or LTLMoP .spec:
               loaded, its map decomposed, its sentences compiled)
``sentences``  a specification text used by a project: every sentence parses
``map``        :func:`fprimepy.maps.load_map` (.yaml, .geojson or LTLMoP .regions)
``topology``   :func:`fprimepy.topology.load_topology`, then every instance built (init checked)
``scenario``   :func:`fprimepy.sim.load_scenario`
``team``       :func:`fprimepy.codegen.team.load_team`, every mission's project loaded
``sequence``   :func:`fprimepy.topology.sequence.parse_sequence` against the dictionary of the
               repository's reference deployment, ``topologies/ref.yaml``
=============  ==========================================================================

A ```` ```json ```` block that is a GeoJSON FeatureCollection is a map too. The team example is
also generated for real (synthesis, links checked), in a slow test.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from fprimepy.codegen.team import load_team
from fprimepy.gds.dictionary import load_dictionary
from fprimepy.maps import load_map
from fprimepy.sim import load_scenario
from fprimepy.spec import compile_path, load_project, parse_sentence
from fprimepy.spec.parser import spec_lines
from fprimepy.topology import load_topology
from fprimepy.topology.sequence import parse_sequence
from tests.shared import ROOT

DOCS = ROOT / "docs"
PAGES = sorted(DOCS.rglob("*.md"))
KINDS = ("project", "sentences", "map", "topology", "scenario", "team", "sequence")

_FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
_HEAD = re.compile(r"#\s*file:\s*(?P<name>[\w.-]+)\s*\((?P<kind>[a-z]+)\)\s*$")


@dataclass(frozen=True)
class FileBlock:
    page: Path
    line: int
    name: str
    kind: str
    text: str

    def __str__(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line} {self.name} ({self.kind})"


def file_blocks(page: Path) -> list[FileBlock]:
    text = page.read_text(encoding="utf-8")
    found = []
    for m in _FENCE.finditer(text):
        line = text[: m.start()].count("\n") + 1
        body = m.group(2)
        head = _HEAD.match(body.splitlines()[0]) if body.strip() else None
        if head:
            found.append(FileBlock(page, line, head["name"], head["kind"], body))
        elif m.group(1) == "json" and json.loads(body).get("type") == "FeatureCollection":
            found.append(FileBlock(page, line, f"map-{line}.geojson", "map", body))
    return found


BLOCKS = [b for page in PAGES for b in file_blocks(page)]


def saved(block: FileBlock, tmp_path: Path) -> Path:
    """Every file block of ``block``'s page written into ``tmp_path``; the path of ``block``'s."""
    for b in file_blocks(block.page):
        (tmp_path / b.name).write_text(b.text, encoding="utf-8")
    return tmp_path / block.name


def test_every_format_page_has_a_complete_example() -> None:
    pages = {
        "project.md": "project",
        "map.md": "map",
        "topology.md": "topology",
        "scenario.md": "scenario",
        "team.md": "team",
        "sequence.md": "sequence",
    }
    for page, kind in pages.items():
        kinds = {b.kind for b in BLOCKS if b.page == DOCS / "formats" / page}
        assert kind in kinds, f"docs/formats/{page} has no complete {kind} file"
    maps = [b for b in BLOCKS if b.page == DOCS / "formats" / "map.md"]
    assert {Path(b.name).suffix for b in maps} == {".yaml", ".geojson", ".regions"}


def test_every_file_block_has_a_known_kind() -> None:
    assert BLOCKS
    unknown = [str(b) for b in BLOCKS if b.kind not in KINDS]
    assert unknown == []


@pytest.mark.parametrize("block", BLOCKS, ids=str)
def test_the_example_file_loads(block: FileBlock, tmp_path: Path) -> None:
    path = saved(block, tmp_path)
    if block.kind == "project":
        compiled = compile_path(path)
        assert compiled.game.sys_vars or compiled.game.env_vars
    elif block.kind == "sentences":
        for sl in spec_lines(block.text):
            parse_sentence(sl.text, sl.line, str(path))
    elif block.kind == "map":
        assert load_map(path).boundary is not None
    elif block.kind == "topology":
        topology = load_topology(path)
        assert topology.instantiate()
    elif block.kind == "scenario":
        load_scenario(path)
    elif block.kind == "team":
        missions, links, _ = load_team(path)
        for mission in missions:
            load_project(mission.spec)
        assert links
    elif block.kind == "sequence":
        dictionary = load_dictionary(ROOT / "topologies" / "ref.yaml")
        assert len(parse_sequence(block.text, dictionary, str(path))) > 0


@pytest.mark.slow
@pytest.mark.parametrize("block", [b for b in BLOCKS if b.kind == "team"], ids=str)
def test_the_team_example_generates_with_its_links(block: FileBlock, tmp_path: Path) -> None:
    from fprimepy.codegen import generate_team

    path = saved(block, tmp_path)
    results = generate_team(path, tmp_path / "dep")
    assert len(results) == len(load_team(path)[0])
    assert load_topology(tmp_path / "dep" / "topology.yaml")
