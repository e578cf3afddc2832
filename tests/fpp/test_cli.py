"""``fprimepy fpp export``: files, dictionary, --check, and exit 2 with nothing written on bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy.cli import main

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "topologies" / "ref.yaml"
DATA = Path(__file__).resolve().parent / "data"


def test_export_with_dictionary_and_check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out, dictionary = tmp_path / "fpp", tmp_path / "RefTopologyDictionary.json"
    code = main(
        ["fpp", "export", str(REF), "-o", str(out), "--dictionary", str(dictionary), "--check"]
    )
    assert code == 0
    assert capsys.readouterr().out.splitlines() == [
        f"wrote {out}: 15 FPP files",
        f"wrote {dictionary}: 16 commands, 33 events, 14 channels, 3 parameters",
        "fpp-check: ok",
    ]
    assert (out / "topology.fpp").read_text().count("topology Ref {") == 1
    assert json.loads(dictionary.read_text())["metadata"]["deploymentName"] == "Ref"


def test_check_reports_fpp_errors_with_file_and_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "fpp"
    code = main(["fpp", "export", str(DATA / "gauge.yaml"), "-o", str(out), "--check"])
    captured = capsys.readouterr()
    assert code == 1
    assert captured.out == f"wrote {out}: 7 FPP files\n"
    gauge = out / "tests/fpp/sample_components/Gauge.fpp"
    source = (
        '        event Pressure(value: U32) severity activity low id 0x0 format "Pressure {.2f}"'
    )
    line = 1 + gauge.read_text().splitlines().index(source)
    col = 1 + source.index('"Pressure')
    assert captured.err.splitlines() == [
        f"{gauge}:{line}:{col}: invalid format string: U32 is not a floating-point type",
        source,
        " " * (col - 1) + "^",
        "fpp-check: 1 error(s)",
    ]


def test_keyword_topology_names_are_escaped(tmp_path: Path) -> None:
    topology = tmp_path / "keyword.yaml"
    topology.write_text(REF.read_text().replace("topology: Ref", "topology: component"))
    assert main(["fpp", "export", str(topology), "-o", str(tmp_path / "fpp"), "--check"]) == 0
    assert "\ntopology $component {\n" in (tmp_path / "fpp" / "topology.fpp").read_text()


def test_a_bad_topology_exits_two_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        REF.read_text().replace(
            "fprimepy.components.demo.Counter", "fprimepy.components.demo.Countr"
        )
    )
    out = tmp_path / "fpp"
    assert (
        main(["fpp", "export", str(bad), "-o", str(out), "--dictionary", str(tmp_path / "d.json")])
        == 2
    )
    assert "did you mean 'Counter'?" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]
