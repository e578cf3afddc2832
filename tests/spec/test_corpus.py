"""Every LTLMoP example of the corpus loads and compiles over the real map decomposition
(``fprimepy.maps``); the verdicts of the real solver match the corpus's expectations."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy import synth
from fprimepy.spec import compile_path
from tests.shared import shared_glob, shared_path

CORPUS = shared_path("corpus/ltlmop")
SPECS = shared_glob("corpus/ltlmop", "*/*.spec")


def _expected_realizable(path: Path) -> bool:
    # dist/testExamples.py: unrealizable iff "unsynth", "unreal" or "unsat" is in the path
    return not any(word in str(path) for word in ("unsynth", "unreal", "unsat"))


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("path", SPECS, ids=[p.name for p in SPECS])
def test_corpus_project_compiles(path: Path) -> None:
    compiled = compile_path(str(path))
    game = compiled.game
    assert game.env_vars == compiled.project.sensors
    assert game.region_encoding is not None
    assert set(game.region_encoding.bits) <= set(game.sys_vars)
    assert compiled.decomposition is not None
    pieces = game.region_encoding.regions
    assert len(pieces) == len(compiled.decomposition.pieces)
    topology = [c for c in game.sys_safety if c.origin.kind == "topology"]
    assert len(topology) == (len(pieces) if len(pieces) > 1 else 0)
    for _part, conjunct in game.conjuncts():
        if conjunct.origin.kind == "sentence":
            assert conjunct.origin.file == str(path)
            line = path.read_text().splitlines()[conjunct.origin.line - 1]  # type: ignore[operator]
            assert line.strip() == conjunct.origin.text


@pytest.mark.usefixtures("corpus")
def test_corpus_locatives_become_decomposed_regions() -> None:
    compiled = compile_path(str(CORPUS / "grocery" / "grocery.spec"))
    assert compiled.decomposition is not None
    assert compiled.decomposition.mapping["between$r1$and$r2$"]
    assert compiled.decomposition.mapping["between$r3$and$r4$"]


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("path", SPECS, ids=[p.name for p in SPECS])
def test_corpus_verdict_matches_expectation(path: Path) -> None:
    compiled = compile_path(str(path))
    solution = synth.solve(compiled.game, semantics=compiled.project.options.semantics)
    assert solution.realizable == _expected_realizable(path)
