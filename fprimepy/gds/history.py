"""A channel's recent values: a bounded ring buffer per channel, drawn as a sparkline.

:class:`ChannelHistory` keeps the last :data:`HISTORY_SAMPLES` values of every channel it is given.
:class:`HistoryView` draws one channel (``history CHANNEL [N]``): a sparkline of its last values,
``▁`` the lowest and ``█`` the highest, with their minimum, maximum and last value;
:class:`HistoryTable` one sparkline a channel (``history``). Both read the buffer when they are
rendered, so a view on the screen follows the channel. Bools count as 0 and 1, enums by their
numbers (shown by name); a channel of strings shows its last values as text.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import Any

from rich.cells import cell_len
from rich.text import Text

from fprimepy.core.fw import TlmRecord
from fprimepy.gds.dictionary import ChannelDef
from fprimepy.gds.records import Wrapped, type_name, value_text, wrap_hanging

__all__ = (
    "BLOCKS",
    "HISTORY_SAMPLES",
    "ChannelHistory",
    "HistoryTable",
    "HistoryView",
    "sparkline",
)

HISTORY_SAMPLES = 240
BLOCKS = "▁▂▃▄▅▆▇█"


def _number(value: Any) -> float | None:
    """A value as a number to draw (bools 0/1, enums by value), ``None`` for one that is not."""
    if isinstance(value, int | float) and not (
        isinstance(value, float) and not math.isfinite(value)
    ):
        return float(value)
    return None


def sparkline(values: Sequence[float]) -> str:
    """One block a value, ``▁`` for the lowest and ``█`` for the highest (a flat series: ``▄``)."""
    if not values:
        return ""
    lo, hi = min(values), max(values)
    if hi == lo:
        return BLOCKS[3] * len(values)
    top = len(BLOCKS) - 1
    return "".join(BLOCKS[int((v - lo) / (hi - lo) * top + 0.5)] for v in values)  # half up


class ChannelHistory:
    """The last ``size`` values (with their times) of each channel."""

    def __init__(self, size: int = HISTORY_SAMPLES) -> None:
        self.size = size
        self._series: dict[str, deque[tuple[float, Any]]] = {}

    def add(self, record: TlmRecord) -> None:
        series = self._series.get(record.qualified_name)
        if series is None:
            series = self._series[record.qualified_name] = deque(maxlen=self.size)
        series.append((float(record.time), record.value))

    def series(self, name: str) -> list[tuple[float, Any]]:
        """``(time, value)`` of the channel's kept values, oldest first."""
        return list(self._series.get(name, ()))

    def names(self) -> list[str]:
        return sorted(self._series)

    def __contains__(self, name: object) -> bool:
        return name in self._series


def _shown(value: Any, definition: ChannelDef | None) -> str:
    if definition is None:
        return value_text(value)
    return value_text(value, definition.type, definition.format)


class HistoryView(Wrapped):
    """One channel's recent values: a heading, a sparkline, and the minimum, maximum and last."""

    def __init__(
        self,
        history: ChannelHistory,
        name: str,
        definition: ChannelDef | None = None,
        count: int | None = None,
    ) -> None:
        self.history = history
        self.name = name
        self.definition = definition
        self.count = count

    def lines(self, width: int) -> list[Text]:
        samples = self.history.series(self.name)
        if self.count is not None:
            samples = samples[-self.count :] if self.count > 0 else []
        kind = f" ({type_name(self.definition.type)})" if self.definition is not None else ""
        head = Text(self.name, style="bold") + Text(kind)
        if not samples:
            return wrap_hanging(head + Text(": no values yet"), width, 2)
        numbers = [_number(v) for _, v in samples]
        if any(n is None for n in numbers):  # strings: the last values as text
            head.append(f": last {len(samples)} value(s)")
            out = wrap_hanging(head, width, 2)
            for _, value in samples[-5:]:
                out += wrap_hanging(Text("  " + _shown(value, self.definition)), width, 2)
            return out
        samples = samples[-max(1, width) :]  # one block a column
        drawn = [n for n in numbers[-len(samples) :] if n is not None]
        span = samples[-1][0] - samples[0][0]
        head.append(f": last {len(samples)} value(s) over {span:.1f} s")
        low = min(range(len(drawn)), key=drawn.__getitem__)
        high = max(range(len(drawn)), key=drawn.__getitem__)
        summary = Text()
        for label, index in (("min", low), ("max", high), ("last", len(drawn) - 1)):
            if summary:
                summary.append("  ")
            summary.append(f"{label} ", style="dim")
            summary.append(_shown(samples[index][1], self.definition))
        return [
            *wrap_hanging(head, width, 2),
            Text(sparkline(drawn), style="green"),
            *wrap_hanging(summary, width, 2),
        ]


class HistoryTable(Wrapped):
    """Every channel with values: its name, a sparkline of its last values, its last value."""

    def __init__(self, history: ChannelHistory, channels: dict[str, ChannelDef]) -> None:
        self.history = history
        self.channels = channels

    def lines(self, width: int) -> list[Text]:
        names = self.history.names()
        if not names:
            return wrap_hanging(Text("no telemetry yet", style="dim"), width, 2)
        rows = []
        for name in names:
            samples = self.history.series(name)
            numbers = [_number(v) for _, v in samples]
            last = _shown(samples[-1][1], self.channels.get(name))
            drawn = [n for n in numbers if n is not None] if None not in numbers else []
            rows.append((name, drawn, last))
        name_width = max(cell_len(n) for n, _, _ in rows)
        out = []
        for name, drawn, last in rows:
            room = width - name_width - cell_len(last) - 2
            if room < 8:  # too narrow for a line each: the name, then the line and the value
                out += wrap_hanging(Text(name, style="bold"), width, 2)
                room = width - cell_len(last) - 3
                spark = sparkline(drawn[-max(0, room) :]) if room > 0 else ""
                out += wrap_hanging(
                    Text("  ") + Text(spark, style="green") + Text(" " + last), width, 2
                )
                continue
            line = Text(name.ljust(name_width), style="bold")
            line.append(" ")
            spark = sparkline(drawn[-room:])
            line.append(spark.ljust(room), style="green")
            line.append(" " + last)
            out.append(line)
        return out
