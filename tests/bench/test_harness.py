"""The benchmark harness: interleaved repetitions, medians, ratios ours / baseline, one JSON line."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools" / "bench"))

from harness import Comparison, Load, compare, print_summary, summary


def _recorder(log: list[str], tag: str, values: list[float]) -> Callable[[], float]:
    it = iter(values)

    def measure() -> float:
        log.append(tag)
        return next(it)

    return measure


def test_repetitions_interleave_and_alternate_which_side_runs_first() -> None:
    log: list[str] = []
    figures = {
        "a": ("s", _recorder(log, "a-base", [1, 2, 3, 4]), _recorder(log, "a-ours", [5, 6, 7, 8])),
        "b": ("ms", _recorder(log, "b-base", [1, 1, 1, 1]), _recorder(log, "b-ours", [2, 2, 2, 2])),
    }
    result = compare(figures, reps=4)
    assert log == [
        *("a-base", "a-ours", "b-base", "b-ours"),
        *("a-ours", "a-base", "b-ours", "b-base"),
        *("a-base", "a-ours", "b-base", "b-ours"),
        *("a-ours", "a-base", "b-ours", "b-base"),
    ]
    assert result["a"] == Comparison("s", (1, 2, 3, 4), (5, 6, 7, 8))
    assert (result["a"].baseline, result["a"].ours, result["a"].ratio) == (2.5, 6.5, 2.6)
    assert result["b"].ratio == 2.0


def test_fewer_than_three_repetitions_are_refused() -> None:
    with pytest.raises(ValueError, match="at least 3 repetitions, not 2"):
        compare({"a": ("s", lambda: 1.0, lambda: 1.0)}, reps=2)


def test_a_zero_baseline_has_no_ratio() -> None:
    assert Comparison("s", (0.0, 0.0, 0.0), (1.0, 1.0, 1.0)).ratio is None


def test_the_last_line_is_the_json_summary_with_baseline_ours_and_ratio(
    capsys: pytest.CaptureFixture[str],
) -> None:
    comparisons = {"rtt_ms": Comparison("ms", (2.0, 1.0, 3.0), (3.0, 4.0, 5.0))}
    print_summary("demo", comparisons, load_start=0.5, reps=3, rtt_ratio=2.0)
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "rtt_ms: ours 4 ms [3 .. 5], baseline 2 ms [1 .. 3], ratio 2"
    last = json.loads(lines[-1])
    assert last["bench"] == "demo" and last["reps"] == 3 and last["rtt_ratio"] == 2.0
    assert last["load"]["start"] == 0.5
    assert last["figures"]["rtt_ms"] == {
        "baseline": 2.0,
        "ours": 4.0,
        "ratio": 2.0,
        "unit": "ms",
        "baseline_runs": [2.0, 1.0, 3.0],
        "ours_runs": [3.0, 4.0, 5.0],
    }


def test_the_summary_keeps_extra_keys_after_the_figures() -> None:
    data = summary("x", {}, Load(1.0, 2.0), 3, results=[{"n": 5}])
    assert list(data) == ["bench", "reps", "load", "figures", "results"]
