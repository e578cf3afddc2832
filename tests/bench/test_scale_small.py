"""tools/bench/scale.py on a 3 x 3 grid: its last line is the JSON summary, with every phase.

The numbers are not checked (speed is measured by the benchmark, never by a timed test): only the
shape of the summary, that the mission is realizable and that its slugsin export reads back.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

SCALE = Path(__file__).resolve().parents[2] / "tools" / "bench" / "scale.py"
PHASES = (
    "compile_s",
    "export_s",
    "realizability_s",
    "slugsin_realizability_s",
    "synth_s",
    "generate_s",
    "startup_s",
    "running_s",
    "total_s",
)


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["auto", "symbolic"])
def test_a_3x3_grid_reports_every_phase(strategy: str) -> None:
    done = subprocess.run(
        [
            *(sys.executable, str(SCALE), "--sizes", "3", "--changes", "10", "--timeout", "120"),
            *("--strategy", strategy),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    data: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    assert data["bench"] == "scale"
    [result] = data["results"]
    assert result["notes"] == [], result["notes"]
    assert result["n"] == 3 and result["regions"] == 9 and result["goals"] == 8
    assert result["strategy"] == strategy
    for key in PHASES:
        assert isinstance(result[key], float) and result[key] > 0, key
    assert result["total_s"] == pytest.approx(result["generate_s"] + result["startup_s"], abs=2e-3)
    assert result["realizable"] is True and result["slugsin_roundtrip"] is True
    assert isinstance(result["states"], int) and result["states"] > 0
    assert result["reaction_median_ms"] > 0 and result["reaction_p99_ms"] >= 0
    assert result["peak_rss_mb"] > 0
