"""Each reworked benchmark, run with its smallest settings: its last line is the JSON summary.

The numbers are not checked (speed is measured by the benchmarks, never by a timed test): only
that every figure carries a baseline, ours and a ratio measured over the repetitions.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

BENCH = Path(__file__).resolve().parents[2] / "tools" / "bench"

SMALLEST = {
    "reaction": (["--changes", "5", "--poll-changes", "2"], {"median_ms", "p99_ms"}),
    "ports": (
        ["--messages", "2000", "--calls", "10000", "--instances", "20"],
        {"async_msgs_per_s", "sync_call_ns", "start_20_s", "stop_20_s"},
    ),
    "maps": (
        ["--sizes", "4", "--rectangles", "8", "--holes", "4"],
        {"enum_n4_s", "refine_n8_s", "convex_n8_s", "convex_holes_s"},
    ),
    "gds": (["-n", "200"], {"events_per_s", "same_process_events_per_s"}),
}


def _last_json(bench: str, args: list[str]) -> dict[str, Any]:
    done = subprocess.run(
        [sys.executable, str(BENCH / f"{bench}.py"), "--reps", "3", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    data: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    return data


@pytest.mark.slow
@pytest.mark.parametrize("bench", sorted(SMALLEST))
def test_the_last_line_has_every_figure_with_baseline_ours_and_ratio(bench: str) -> None:
    args, expected = SMALLEST[bench]
    data = _last_json(bench, args)
    assert data["bench"] == bench and data["reps"] == 3
    figures = data["figures"]
    assert expected <= set(figures)
    for name, figure in figures.items():
        assert {"baseline", "ours", "ratio", "unit"} <= set(figure), name
        assert len(figure["baseline_runs"]) == len(figure["ours_runs"]) == 3, name
        assert figure["baseline"] > 0 and figure["ours"] > 0, name
        assert figure["ratio"] == pytest.approx(figure["ours"] / figure["baseline"], rel=1e-3)
