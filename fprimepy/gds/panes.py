"""The console's telemetry pane: each channel's last value, formatted by its type, never cut.

:class:`TelemetryPane` fits the width it is rendered in: channel, value and time in columns when
they fit; without the time when they do not; the name and the value on a line each when even that
is too wide. The value column is as wide as the values that fit in it; a longer value (a long
string) wraps on the lines under its channel.
"""

from __future__ import annotations

from rich.cells import cell_len
from rich.text import Text

from fprimepy.core.fw import TlmRecord
from fprimepy.gds.dictionary import ChannelDef
from fprimepy.gds.records import Wrapped, time_text, value_text, wrap_hanging

__all__ = ("TelemetryPane", "channel_value")

MIN_VALUE = 8  # a value column narrower than this: no time column, then no columns at all


def channel_value(record: TlmRecord, definition: ChannelDef | None) -> str:
    """The record's value as the pane shows it (by the channel's type and format)."""
    if definition is None:
        return value_text(record.value)
    return value_text(record.value, definition.type, definition.format)


class TelemetryPane(Wrapped):
    """The last value of each channel, by name."""

    def __init__(
        self,
        telemetry: dict[str, TlmRecord],
        channels: dict[str, ChannelDef],
        *,
        date: bool = False,
    ) -> None:
        self.telemetry = telemetry
        self.channels = channels
        self.date = date

    def rows(self) -> list[tuple[str, str, str]]:
        return [
            (
                name,
                channel_value(record, self.channels.get(name)),
                time_text(record.time, date=self.date),
            )
            for name, record in sorted(self.telemetry.items())
        ]

    def lines(self, width: int) -> list[Text]:
        rows = self.rows()
        if not rows:
            return wrap_hanging(Text("no telemetry yet", style="dim"), width, 2)
        name_w = max(cell_len(n) for n, _, _ in [*rows, ("channel", "", "")])
        time_w = max(cell_len(t) for _, _, t in rows)
        with_time = width >= name_w + 2 + MIN_VALUE + 2 + time_w
        if not with_time and width < name_w + 2 + MIN_VALUE:
            return self._stacked(rows, width)
        room = width - name_w - 2 - (time_w + 2 if with_time else 0)
        fitting = [cell_len(v) for _, v, _ in rows if cell_len(v) <= room]
        value_w = min(room, max([len("value"), *fitting]))  # a longer value wraps under its name
        head = Text("channel".ljust(name_w + 2) + "value".rjust(value_w), style="dim")
        if with_time:
            head.append("  time")
        out = [head]
        for name, value, when in rows:
            line = Text(name.ljust(name_w), style="bold")
            if cell_len(value) <= value_w:
                line.append("  " + value.rjust(value_w))
                if with_time:
                    line.append("  " + when, style="dim")
                out.append(line)
                continue
            # too long for its column: the time beside the name, the value wrapped under them
            if with_time:
                line.append(" " * (value_w + 4) + when, style="dim")
            else:
                line = Text(name, style="bold")
            out.append(line)
            out += wrap_hanging(Text("  " + value), width, 2)
        return out

    @staticmethod
    def _stacked(rows: list[tuple[str, str, str]], width: int) -> list[Text]:
        out: list[Text] = []
        for name, value, _ in rows:
            if cell_len(name) + 1 + cell_len(value) <= width:
                gap = width - cell_len(name) - cell_len(value)
                out.append(Text(name, style="bold") + Text(" " * gap + value))
            else:
                out += wrap_hanging(Text(name, style="bold"), width, 2)
                out += wrap_hanging(Text("  " + value), width, 2)
        return out
