"""``fprimepy spec check | compile | convert``: output and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.spec import compile_path, load_project
from tests.shared import shared_path

FIREFIGHTING = shared_path("corpus/ltlmop/firefighting/firefighting.spec")


@pytest.mark.usefixtures("corpus")
def test_check_prints_propositions_pieces_and_conjunct_counts(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["spec", "check", str(FIREFIGHTING)]) == 0
    out = capsys.readouterr().out
    assert "firefighting: propositions" in out
    assert "person, hazardous_item" in out
    # LTLMoP's RegionMapping numbers, in the order of the region encoding
    assert "pieces" in out and "p5, p3, p7, p8, p6, p4" in out
    rows = {line.split()[0]: line.split()[1:] for line in out.splitlines() if "│" in line}
    assert rows["sys_safety"] == ["│", "10", "│", "7"]
    assert rows["sys_liveness"] == ["│", "6", "│", "0"]


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("fmt", ["json", "slugsin", "jtlv"])
def test_compile_writes_the_format(
    fmt: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "ff"
    assert main(["spec", "compile", str(FIREFIGHTING), "--format", fmt, "-o", str(out)]) == 0
    if fmt == "json":
        assert json.loads(out.read_text())["name"] == "firefighting"
    elif fmt == "slugsin":
        assert out.read_text().count("[SYS_TRANS]") == 1
    else:
        assert (tmp_path / "ff.smv").read_text().startswith("-- Skeleton SMV file")
        assert "LTLSPEC -- Guarantees" in (tmp_path / "ff.ltl").read_text()
    assert capsys.readouterr().out.startswith("wrote ")


@pytest.mark.usefixtures("corpus")
def test_convert_writes_a_project_and_its_sentences(tmp_path: Path) -> None:
    out = tmp_path / "conv" / "firefighting.yaml"
    assert main(["spec", "convert", str(FIREFIGHTING), "-o", str(out)]) == 0
    txt = out.with_suffix(".txt")
    assert txt.read_text().splitlines()[:2] == ["# Initial conditions", "Env starts with false"]
    project = load_project(out)
    assert project.spec_path == txt
    assert project.options.semantics == "robotics"
    assert len(compile_path(str(out)).game.sys_safety) == len(
        compile_path(str(FIREFIGHTING)).game.sys_safety
    )


@pytest.mark.usefixtures("corpus")
def test_convert_inline_keeps_the_sentences_in_the_project(tmp_path: Path) -> None:
    out = tmp_path / "ff.yaml"
    assert main(["spec", "convert", str(FIREFIGHTING), "-o", str(out), "--inline"]) == 0
    assert not out.with_suffix(".txt").exists()
    assert "specification: |" in out.read_text()
    assert (
        load_project(out)
        .source.line(out.read_text().splitlines().index("  Env starts with false") + 1)
        .strip()
        == "Env starts with false"
    )


@pytest.mark.usefixtures("corpus")
def test_convert_of_a_bad_spec_writes_nothing(tmp_path: Path) -> None:
    bad = tmp_path / "bad.spec"
    bad.write_text(
        FIREFIGHTING.read_text()
        .replace("Visit", "Vist", 1)
        .replace("visit all rooms", "vist all rooms")
    )
    out = tmp_path / "bad.yaml"
    assert main(["spec", "convert", str(bad), "-o", str(out)]) == 2
    assert not out.exists() and not out.with_suffix(".txt").exists()


def test_missing_file_is_exit_code_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["spec", "check", str(tmp_path / "nothing.yaml")]) == 2
    assert "no such project file" in capsys.readouterr().err


@pytest.mark.usefixtures("corpus")
def test_check_ltl_prints_each_sentence_with_its_formulas(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["spec", "check", str(FIREFIGHTING), "--ltl"]) == 0
    out = capsys.readouterr().out
    assert "firefighting: sentences and their LTL" in out
    assert "sys_liveness" in out


@pytest.mark.usefixtures("corpus")
def test_readable_formulas_name_regions_and_stay() -> None:
    from fprimepy.formats.infix import to_infix as infix
    from fprimepy.spec.readable import readable

    compiled = compile_path(str(FIREFIGHTING))
    texts = {
        info.text: [infix(readable(f, compiled.regions)) for _, f in info.conjuncts]
        for info in compiled.sentences
    }
    assert texts["If you did not activate carrying_item then always not porch"] == [
        "!carrying_item -> !porch'"
    ]
    assert texts["If you are activating pick_up then stay there"] == ["pick_up' -> STAY_THERE"]
    assert texts[
        "Do drop if and only if you are in porch and you are activating carrying_item"
    ] == ["(porch' & carrying_item') <-> drop'"]
