"""``fprimepy log plot DIR CHANNEL... -o FILE.png``: channels of a run log over time (issue #12)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.gds.logplot import read_series

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "topologies" / "ref.yaml"
PNG = b"\x89PNG\r\n\x1a\n"


def fprimepy(*argv: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "fprimepy.cli", *argv],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


@pytest.fixture(scope="module")
def run_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The log of 20 s of the reference deployment on the virtual clock."""
    here = tmp_path_factory.mktemp("logplot")
    log = here / "log"
    done = fprimepy(
        "run", str(REF), "--virtual-time", "--duration", "20", "--log-dir", str(log), cwd=here
    )
    assert done.returncode == 0, done.stderr
    assert (log / "telemetry.jsonl").exists()
    return log


def test_log_plot_draws_a_channel_into_a_png(run_log: Path) -> None:
    out = run_log / "p.png"
    done = fprimepy("log", "plot", str(run_log), "signalGen.Output", "-o", str(out), cwd=run_log)
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"wrote {out}\n"
    data = out.read_bytes()
    assert data.startswith(PNG) and len(data) > 10_000
    assert [p.name for p in run_log.iterdir() if p.name.startswith(".p.png")] == []  # atomic


def test_log_plot_draws_several_channels_of_every_kind(run_log: Path) -> None:
    out = run_log / "several.png"
    channels = ["signalGen.Output", "counter.Count", "signalGen.Type", "signalGen.Running"]
    done = fprimepy("log", "plot", str(run_log), *channels, "-o", str(out), cwd=run_log)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes().startswith(PNG)
    series = read_series(run_log)
    assert len(series["signalGen.Output"]) > 150  # 10 Hz for 20 s
    assert {type(v) for _, v in series["signalGen.Running"]} == {bool}


def test_log_plot_of_an_unknown_channel_says_which_it_meant_and_exits_two(
    run_log: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = run_log / "bad.png"
    assert main(["log", "plot", str(run_log), "signalGen.Outptu", "-o", str(out)]) == 2
    assert capsys.readouterr().err == (
        f"error: {run_log / 'telemetry.jsonl'}: no channel 'signalGen.Outptu' in the log; "
        "did you mean 'signalGen.Output'?\n"
    )
    assert not out.exists()


def test_log_plot_refuses_a_folder_without_telemetry_and_an_unknown_format(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "events.jsonl").write_text("")
    assert main(["log", "plot", str(tmp_path), "a.B", "-o", str(tmp_path / "x.png")]) == 2
    assert "no telemetry.jsonl here" in capsys.readouterr().err
    (tmp_path / "telemetry.jsonl").write_text(
        json.dumps({"time": 1.0, "channel": "a.B", "value": 1}) + "\n"
    )
    assert main(["log", "plot", str(tmp_path), "a.B", "-o", str(tmp_path / "x.txt")]) == 2
    err = capsys.readouterr().err
    assert "cannot write a .txt picture" in err and err.count("\n") == 1
    assert main(["log", "plot", str(tmp_path), "a.B", "-o", str(tmp_path / "x.svg")]) == 0
    assert (tmp_path / "x.svg").read_text().lstrip().startswith("<?xml")
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "x.txt").exists()
