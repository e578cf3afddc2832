"""What every benchmark of ``tools/bench/`` shares: interleaved repetitions of ours against a
baseline measured in the same run, medians and spread, the machine's load, one JSON summary line.

A benchmark names its figures, and for each gives two callables returning one measurement (seconds,
messages per second, milliseconds ...): the baseline's and ours. :func:`compare` runs them
``reps`` times (at least 3), interleaved (baseline then ours, then ours then baseline on the next
repetition, so a drift of the machine's speed hits both sides alike), and returns a
:class:`Comparison` per figure. ``ratio`` is always ``ours / baseline`` of the medians: below 1 is
faster for a time, above 1 is more for a rate; each benchmark states its target in those terms.

:func:`summary` makes the last line every benchmark prints::

    {"bench": "reaction", "reps": 3, "load": {"start": 0.4, "end": 0.6},
     "figures": {"median_ms": {"baseline": 250.1, "ours": 0.21, "ratio": 0.00084,
                               "unit": "ms", "baseline_runs": [...], "ours_runs": [...]}}, ...}

Data is found relative to the repository (``ROOT``), never by an absolute path.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = (
    "MIN_REPS",
    "ROOT",
    "Comparison",
    "Load",
    "add_reps_argument",
    "compare",
    "print_summary",
    "summary",
)

ROOT = Path(__file__).resolve().parents[2]
MIN_REPS = 3


@dataclass(frozen=True)
class Comparison:
    """One figure: every run of the baseline and of ours, in the order they ran."""

    unit: str
    baseline_runs: tuple[float, ...]
    ours_runs: tuple[float, ...]

    @property
    def baseline(self) -> float:
        return statistics.median(self.baseline_runs)

    @property
    def ours(self) -> float:
        return statistics.median(self.ours_runs)

    @property
    def ratio(self) -> float | None:
        """``ours / baseline`` of the medians (``None`` for a baseline of 0)."""
        return self.ours / self.baseline if self.baseline else None

    def as_json(self) -> dict[str, Any]:
        ratio = self.ratio
        return {
            "baseline": _round(self.baseline),
            "ours": _round(self.ours),
            "ratio": None if ratio is None else _round(ratio),
            "unit": self.unit,
            "baseline_runs": [_round(v) for v in self.baseline_runs],
            "ours_runs": [_round(v) for v in self.ours_runs],
        }

    def line(self, name: str) -> str:
        """``median_ms: ours 0.21 ms [0.2 .. 0.25], baseline 250 ms [..], ratio 0.00084``."""
        ratio = self.ratio
        return (
            f"{name}: ours {_g(self.ours)} {self.unit} [{_g(min(self.ours_runs))} .. "
            f"{_g(max(self.ours_runs))}], baseline {_g(self.baseline)} {self.unit} "
            f"[{_g(min(self.baseline_runs))} .. {_g(max(self.baseline_runs))}], ratio "
            + ("n/a" if ratio is None else _g(ratio))
        )


@dataclass(frozen=True)
class Load:
    """The 1-minute load average when the benchmark started and when it ended."""

    start: float
    end: float

    @staticmethod
    def now() -> float:
        return round(os.getloadavg()[0], 2) if hasattr(os, "getloadavg") else 0.0


def _round(value: float) -> float:
    return float(f"{value:.6g}")


def _g(value: float) -> str:
    return f"{value:.4g}"


def add_reps_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--reps",
        type=int,
        default=MIN_REPS,
        metavar="N",
        help=f"interleaved repetitions of each side (at least {MIN_REPS}; default {MIN_REPS})",
    )


def compare(
    figures: Mapping[str, tuple[str, Callable[[], float], Callable[[], float]]],
    reps: int = MIN_REPS,
    *,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Comparison]:
    """Measure each figure ``reps`` times on each side, interleaved.

    ``figures`` maps a name to ``(unit, baseline, ours)``: two callables that each make one
    measurement. Repetition ``i`` runs every figure's baseline then ours for even ``i``, ours then
    the baseline for odd ``i``.

    Raises:
        ValueError: for fewer than :data:`MIN_REPS` repetitions.
    """
    if reps < MIN_REPS:
        raise ValueError(f"at least {MIN_REPS} repetitions, not {reps}")
    runs: dict[str, tuple[list[float], list[float]]] = {name: ([], []) for name in figures}
    for i in range(reps):
        for name, (_, baseline, ours) in figures.items():
            sides = ((0, baseline), (1, ours)) if i % 2 == 0 else ((1, ours), (0, baseline))
            for side, measure in sides:
                runs[name][side].append(float(measure()))
            if progress is not None:
                progress(
                    f"  rep {i + 1}/{reps} {name}: baseline {_g(runs[name][0][-1])}, "
                    f"ours {_g(runs[name][1][-1])}"
                )
    return {
        name: Comparison(figures[name][0], tuple(base), tuple(ours))
        for name, (base, ours) in runs.items()
    }


def summary(
    bench: str,
    comparisons: Mapping[str, Comparison],
    load: Load,
    reps: int,
    **extra: Any,
) -> dict[str, Any]:
    """The JSON summary: the figures, then ``extra`` keys (a benchmark's headline ratios)."""
    return {
        "bench": bench,
        "reps": reps,
        "load": {"start": load.start, "end": load.end},
        "figures": {name: c.as_json() for name, c in comparisons.items()},
        **extra,
    }


def print_summary(
    bench: str,
    comparisons: Mapping[str, Comparison],
    load_start: float,
    reps: int,
    **extra: Any,
) -> None:
    """Print one line per figure, then the JSON summary as the last line."""
    for name, comparison in comparisons.items():
        print(comparison.line(name))
    load = Load(load_start, Load.now())
    print(f"load average: {load.start} at start, {load.end} at end")
    sys.stdout.flush()
    print(json.dumps(summary(bench, comparisons, load, reps, **extra)), flush=True)
