"""The failure catalogue of ``unsynth/unsynth_simple.spec`` (``reference/ltlmop.md`` §3): each
commented block, uncommented on its own, compiles; the real solver finds every system failure
unrealizable, and every environment failure realizable (a GR(1) game the environment loses)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from fprimepy import synth
from fprimepy.spec import SourceText, compile_project, load_project
from tests.shared import shared_path

SPEC = shared_path("corpus/ltlmop/unsynth/unsynth_simple.spec")


def _blocks() -> list[tuple[str, tuple[tuple[int, str], ...]]]:
    blocks: list[tuple[str, list[tuple[int, str]]]] = []
    for number, text in load_project(SPEC).source.lines:
        title = text.strip("#").strip()
        if text.startswith("##") and not text.startswith("###") and title:
            blocks.append((title, []))
        elif blocks and text.startswith("#") and not text.startswith("##") and text[1:].strip():
            blocks[-1][1].append((number, text[1:]))
        elif blocks and text.strip() and not text.startswith("#"):
            blocks[-1][1].append((number, text))
    return [(title, tuple(lines)) for title, lines in blocks if lines]


#: the cases; one placeholder when the corpus is absent (its tests then skip, or fail in CI)
BLOCKS = _blocks() if SPEC.is_file() else [("<no LTLMoP corpus>", ())]


@pytest.mark.usefixtures("corpus")
def test_the_catalogue_has_ten_cases() -> None:
    assert len(BLOCKS) == 10


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize(("title", "lines"), BLOCKS, ids=[b[0] for b in BLOCKS])
def test_failure_case_verdict(title: str, lines: tuple[tuple[int, str], ...]) -> None:
    project = replace(
        load_project(SPEC),
        sensors=("fire", "person", "hazardous_item"),
        disabled=(),
        source=SourceText(str(SPEC), lines),
    )
    compiled = compile_project(project)
    assert {c.origin.line for _, c in compiled.game.conjuncts() if c.origin.kind == "sentence"} <= {
        n for n, _ in lines
    }
    realizable = synth.solve(compiled.game, semantics="robotics").realizable
    assert realizable == title.startswith("Environment")
