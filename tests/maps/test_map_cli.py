"""``fprimepy map show`` and ``fprimepy map decompose``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from fprimepy.cli import main
from tests.maps.mapkit import CORPUS, SPECS

RESCAP = str(SPECS / "rescap" / "map.yaml")


def test_map_show_writes_the_picture(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "map.png"
    assert main(["map", "show", RESCAP, "-o", str(target)]) == 0
    assert target.stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "nofly" in out and f"wrote {target}" in out


def test_map_show_prints_a_route(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["map", "show", RESCAP, "--route", "p1", "p11"]) == 0
    assert "route: p1 -> p2 -> p12 -> p11" in capsys.readouterr().out


def test_map_decompose_prints_the_pieces_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["map", "decompose", RESCAP]) == 0
    out = capsys.readouterr().out
    assert "12 pieces" in out
    row = next(line for line in out.splitlines() if "│ p1 " in line)
    assert row.split("│")[1:5] == [" p1    ", " left         ", " 30000.0 ", " p2 p4 p7        "]


def test_map_decompose_writes_yaml_with_mapping_and_adjacency(tmp_path: Path) -> None:
    target = tmp_path / "pieces.yaml"
    assert main(["map", "decompose", RESCAP, "-o", str(target)]) == 0
    data = yaml.safe_load(target.read_text())
    assert data["mapping"]["left"] == ["p1", "p2"]
    assert data["mapping"]["others"] == []
    assert data["adjacency"]["p1"] == ["p2", "p4", "p7"]
    assert data["pieces"][0] == {
        "name": "p1",
        "regions": ["left"],
        "point": [100.0, 225.0],
        "area": 30000.0,
        "polygon": data["pieces"][0]["polygon"],
    }
    assert {"a": "p1", "b": "p2", "length": 150.0} in data["faces"]


@pytest.mark.usefixtures("corpus")
def test_map_decompose_reads_ltlmop_regions_and_writes_json(tmp_path: Path) -> None:
    target = tmp_path / "pieces.json"
    source = CORPUS / "firefighting" / "floorplan.regions"
    assert main(["map", "decompose", str(source), "-o", str(target)]) == 0
    data = json.loads(target.read_text())
    assert data["units"] == "px"
    assert sorted(data["mapping"]) == sorted(
        ["kitchen", "porch", "deck", "bedroom", "dining", "living", "others"]
    )


def test_map_decompose_writes_an_ltlmop_decomposed_map(tmp_path: Path) -> None:
    target = tmp_path / "rescap_decomposed.regions"
    assert main(["map", "decompose", RESCAP, "-o", str(target)]) == 0
    text = target.read_text()
    assert text.startswith("# This is a region definition file for the LTLMoP toolkit.")
    assert "\np1\tp2\t200\t-300\t200\t-150\n" in text


def test_map_decompose_without_decomposition_keeps_regions(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["map", "decompose", RESCAP, "--no-decompose"]) == 0
    assert "5 pieces" in capsys.readouterr().out


def test_bad_map_exits_2_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("regions: []\n")
    target = tmp_path / "out.yaml"
    assert main(["map", "decompose", str(bad), "-o", str(target)]) == 2
    assert main(["map", "show", str(bad), "-o", str(tmp_path / "out.png")]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]
    err = capsys.readouterr().err
    assert f"error: {bad}:1: map has no boundary region" in err
    assert "Traceback" not in err


def test_bad_output_suffix_exits_2_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["map", "decompose", RESCAP, "-o", str(tmp_path / "out.txt")]) == 2
    assert "cannot write a decomposition as '.txt'" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())


def test_missing_map_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["map", "show", str(tmp_path / "none.regions")]) == 2
    assert "no such map file" in capsys.readouterr().err
