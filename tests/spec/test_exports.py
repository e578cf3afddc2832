"""The game's exports are well-formed and say the same thing as the game."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy import synth
from fprimepy.formats.infix import parse_ltl
from fprimepy.logic.formula import Formula, conj
from fprimepy.logic.game import PARTS
from fprimepy.spec import (
    compile_path,
    game_to_json,
    game_to_ltl,
    game_to_slugsin,
    game_to_smv,
    write_jtlv,
    write_slugsin,
)
from tests.shared import shared_glob, shared_path
from tests.spec.speckit import compile_text, equivalent, parse_prefix, read_slugsin

CORPUS = shared_path("corpus/ltlmop")
SPECS = shared_glob("corpus/ltlmop", "*/*.spec")
SECTION_OF = {
    "env_init": "ENV_INIT",
    "sys_init": "SYS_INIT",
    "env_safety": "ENV_TRANS",
    "sys_safety": "SYS_TRANS",
    "env_liveness": "ENV_LIVENESS",
    "sys_liveness": "SYS_LIVENESS",
}


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("path", SPECS, ids=[p.name for p in SPECS])
def test_slugsin_of_corpus_project_parses_back_to_the_same_game(path: Path, tmp_path: Path) -> None:
    game = compile_path(str(path)).game
    out = tmp_path / "g.slugsin"
    write_slugsin(game, out)
    sections = read_slugsin(out.read_text())
    assert list(sections) == [
        "INPUT",
        "OUTPUT",
        "ENV_INIT",
        "SYS_INIT",
        "ENV_TRANS",
        "SYS_TRANS",
        "ENV_LIVENESS",
        "SYS_LIVENESS",
    ]
    assert sections["INPUT"] == list(game.env_vars)
    assert sections["OUTPUT"] == list(game.sys_vars)
    for part, section in SECTION_OF.items():
        formulas = [c.formula for c in game.part(part)]  # type: ignore[arg-type]
        back = [parse_prefix(line) for line in sections[section]]
        assert len(back) == len(formulas)
        for original, parsed in zip(formulas, back, strict=True):
            assert equivalent(original, parsed)


@pytest.mark.usefixtures("corpus")
def test_slugsin_matches_the_corpus_layout() -> None:
    corpus = read_slugsin(shared_path("corpus/gr1/grid_4x4_k2.slugsin").read_text())
    ours = read_slugsin(game_to_slugsin(compile_text("Visit r1").game))
    assert list(ours) == list(corpus)


@pytest.mark.usefixtures("corpus")
def test_jtlv_pair_declares_the_variables_and_parses_back(tmp_path: Path) -> None:
    game = compile_path(str(CORPUS / "firefighting" / "firefighting.spec")).game
    smv, ltl = tmp_path / "ff.smv", tmp_path / "ff.ltl"
    write_jtlv(game, smv, ltl)
    assert smv.read_text() == game_to_smv(game)
    module_sys = smv.read_text().split("MODULE sys -- outputs")[1]
    assert [v.split(":")[0].strip() for v in module_sys.splitlines() if ": boolean" in v] == list(
        game.sys_vars
    )
    text = ltl.read_text()
    assert text == game_to_ltl(game)
    assumptions, guarantees = text.split("LTLSPEC -- Guarantees")
    for side, body in (
        ("env", assumptions.split("LTLSPEC -- Assumptions")[1]),
        ("sys", guarantees),
    ):
        formula = body.strip().rstrip(";")
        conjuncts = parse_ltl(formula)
        by_kind: dict[str, list[Formula]] = {"init": [], "safety": [], "liveness": []}
        for kind, f in conjuncts:
            by_kind[kind].append(f)
        for kind in ("init", "safety", "liveness"):
            originals = [c.formula for c in game.part(f"{side}_{kind}")]  # type: ignore[arg-type]
            parsed = by_kind[kind]
            if not originals:
                assert [str(p) for p in parsed] == ["TRUE"]
                continue
            if kind == "init":
                assert equivalent(conj(originals), conj(parsed))
                continue
            assert len(parsed) == len(originals)
            for original, back in zip(originals, parsed, strict=True):
                assert equivalent(original, back)


@pytest.mark.usefixtures("corpus")
def test_json_has_the_corpus_shape_and_the_same_formulas() -> None:
    game = compile_path(str(CORPUS / "firefighting" / "firefighting.spec")).game
    data = json.loads(json.dumps(game_to_json(game, "robotics")))
    corpus = json.loads(shared_path("corpus/gr1/grid_4x4_k2.json").read_text())
    for key in ("env_vars", "sys_vars", *PARTS):
        assert type(data[key]) is type(corpus[key]), key
    assert data["env_vars"] == list(game.env_vars)
    assert data["region_encoding"]["bits"] == ["bit0", "bit1", "bit2"]
    for part in PARTS:
        formulas = [c.formula for c in game.part(part)]
        texts = [data[part]] if isinstance(data[part], str) else data[part]
        parsed = [f for text in texts for _, f in parse_ltl(text)]
        if part.endswith("init"):
            assert equivalent(conj(formulas), conj(parsed))
        else:
            assert len(parsed) == len(formulas)
            assert all(equivalent(a, b) for a, b in zip(formulas, parsed, strict=True))
        assert len(data["origins"][part]) == len(formulas)


@pytest.mark.usefixtures("corpus")
def test_json_is_read_by_the_synthesizer(tmp_path: Path) -> None:
    game = compile_path(str(CORPUS / "firefighting" / "firefighting.spec")).game
    path = tmp_path / "ff.json"
    path.write_text(json.dumps(game_to_json(game)))
    again = synth.read_game_json(path)
    assert again.env_vars == game.env_vars and again.sys_vars == game.sys_vars
    assert len(again.sys_safety) == len(game.sys_safety)
