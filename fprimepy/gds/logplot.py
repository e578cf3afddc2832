"""Channels over time from a run log, as a picture (``fprimepy log plot DIR CHANNEL... -o FILE``).

:func:`read_series` reads a log folder's ``telemetry.jsonl`` (what ``fprimepy run --log-dir`` and
the console write, :mod:`fprimepy.gds.runlog`) into one ``(time, value)`` series a channel;
:func:`plot_channels` draws the chosen ones with matplotlib's Agg canvas (no display needed), one
subplot a channel sharing the time axis, in seconds since the log's first sample. Numbers are
drawn as lines; integers, bools (0/1) and enums (by name, in order of first appearance) as steps.
"""

from __future__ import annotations

import difflib
import sys
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.files import atomic_path
from fprimepy.gds.runlog import Damage, log_time, read_jsonl

__all__ = ("Series", "plot_channels", "read_series")

Series = list[tuple[float, Any]]
_LARGEST = int(sys.float_info.max)  # an integer beyond this is no float


def read_series(folder: Path | str, damage: Damage | None = None) -> dict[str, Series]:
    """Every channel of a log folder's ``telemetry.jsonl``: ``(time, value)``, oldest first.

    A damaged line (see :mod:`fprimepy.gds.runlog`), or an entry without a channel, a time tag or a
    value, is skipped and counted in ``damage``.

    Raises:
        InputError: for a folder without telemetry.
    """
    path = Path(folder) / "telemetry.jsonl"
    if not path.exists():
        raise InputError("no telemetry.jsonl here", Location(str(folder)))
    damage = damage if damage is not None else Damage()
    series: dict[str, Series] = {}
    for number, entry in read_jsonl(path, damage):
        name, t, value = entry.get("channel"), log_time(entry.get("time")), entry.get("value")
        if not isinstance(name, str) or t is None or "value" not in entry:
            damage.add(path, number, "bad telemetry entry: needs a channel, a time and a value")
            continue
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) > _LARGEST:
            damage.add(path, number, "bad telemetry entry: a value too large to draw")
            continue
        series.setdefault(name, []).append((t, value))
    for values in series.values():
        values.sort(key=lambda p: p[0])
    return series


def _choose(series: dict[str, Series], channels: list[str], where: str) -> None:
    for name in channels:
        if name not in series:
            close = difflib.get_close_matches(name, list(series), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"no channel {name!r} in the log{hint}", Location(where))


def _numbers(values: list[Any]) -> tuple[list[float], list[str] | None]:
    """The values to draw, and the names of the levels when they are not numbers (bools
    ``false``/``true``; enums and strings by name, in order of first appearance)."""
    if all(isinstance(v, bool) for v in values):
        return [float(v) for v in values], ["false", "true"]
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return [float(v) for v in values], None
    levels: list[str] = []
    for v in values:
        if str(v) not in levels:
            levels.append(str(v))
    return [float(levels.index(str(v))) for v in values], levels


def plot_channels(
    folder: Path | str,
    channels: list[str],
    out: Path | str,
    *,
    title: str | None = None,
    damage: Damage | None = None,
) -> Path:
    """Draw ``channels`` of the log in ``folder`` over time into the image ``out`` (PNG, SVG, PDF
    by its suffix); damaged lines of the log are skipped and counted in ``damage``.

    Raises:
        InputError: for an unknown channel (with the closest known name), or a log without
            telemetry.
    """
    from matplotlib.figure import Figure

    target = Path(out)
    fmt = target.suffix.lstrip(".").lower() or "png"
    formats = Figure().canvas.get_supported_filetypes()
    if fmt not in formats:
        raise InputError(
            f"-o: cannot write a .{fmt} picture; one of " + ", ".join(sorted(formats)),
            Location(str(target)),
        )
    series = read_series(folder, damage)
    where = str(Path(folder) / "telemetry.jsonl")
    if not series:
        raise InputError("the log has no telemetry", Location(where))
    _choose(series, channels, where)
    start = min(s[0][0] for s in series.values())
    end = max(s[-1][0] for s in series.values())
    figure = Figure(figsize=(9, 1.2 + 2.2 * len(channels)), layout="constrained")
    axes = figure.subplots(len(channels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(axes, channels, strict=True):
        points = series[name]
        times = [t - start for t, _ in points]
        values, levels = _numbers([v for _, v in points])
        stepped = levels is not None or all(isinstance(v, int) for _, v in points)
        if stepped:  # a value holds until the next one (an on-change channel: to the log's end)
            times.append(end - start)
            values.append(values[-1])
        ax.plot(
            times,
            values,
            drawstyle="steps-post" if stepped else "default",
            marker="." if len(points) < 50 else None,
            markevery=list(range(len(points))),  # the samples, not the held end
            label=name,
        )
        if levels is not None:
            ax.set_yticks(range(len(levels)), levels)
            ax.set_ylim(-0.25, len(levels) - 0.75)
        ax.set_ylabel(name.rsplit(".", 1)[-1])
        ax.legend(loc="lower right", bbox_to_anchor=(1, 1), frameon=False, fontsize="small")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time since the first sample (s)")
    figure.suptitle(title or f"{Path(folder).name}: {', '.join(channels)}")
    with atomic_path(target) as temporary:
        figure.savefig(temporary, format=fmt)
    return target
