"""How events and values look on a terminal: coloured by severity, time-tagged for a person, and
wrapped, never cut.

Time tags are workstation time (Unix seconds; see :mod:`fprimepy.core.clock`), shown by
:func:`time_text` as UTC (``2026-12-17T05:06:39.000123Z``, the form a sequence file takes for an
absolute time). A tag before 1971 comes from a clock without an epoch (a virtual clock's default,
as in tests and simulations): it is shown as seconds since the start, ``12.300000``. The live
console's panes, which are narrow, leave out the date (``05:06:39.000123Z``).

:class:`EventLine` is an event as the console shows it: wrapped at the width it is given, each
continuation line indented under the message (under the event's name when the time, severity and
name leave too little room). :func:`value_text` writes a telemetry value by its type.
"""

from __future__ import annotations

import abc
import enum
import re
from datetime import UTC, datetime
from typing import Any

from rich.cells import cell_len
from rich.console import Console, ConsoleOptions, RenderResult
from rich.measure import Measurement
from rich.text import Text

from fprimepy.core.events import python_format
from fprimepy.core.fw import EventRecord, Severity, Time
from fprimepy.core.types import fw_type_of

__all__ = (
    "SEVERITY_STYLES",
    "EventLine",
    "Wrapped",
    "event_text",
    "time_text",
    "type_name",
    "value_text",
    "wrap_hanging",
)

SEVERITY_STYLES: dict[Severity, str] = {
    Severity.FATAL: "bold white on red",
    Severity.WARNING_HI: "bold red",
    Severity.WARNING_LO: "yellow",
    Severity.COMMAND: "cyan",
    Severity.ACTIVITY_HI: "green",
    Severity.ACTIVITY_LO: "default",
    Severity.DIAGNOSTIC: "dim",
}

CALENDAR_FROM = 365 * 86400  # 1971-01-01T00:00:00Z: earlier tags are durations
_CALENDAR_BASES = (2, 3)  # TB_WORKSTATION_TIME, TB_SC_TIME (fprime-gds dates these two too)


def time_text(t: Time | float, *, date: bool = True) -> str:
    """``2026-12-17T05:06:39.000123Z`` (``05:06:39.000123Z`` without ``date``) for a Unix time,
    ``12.300000`` for one before 1971 or of another time base (``TB_NONE``, ``TB_PROC_TIME``)."""
    tag = t if isinstance(t, Time) else Time.from_float(t)
    if tag.base not in _CALENDAR_BASES or tag.seconds < CALENDAR_FROM:
        return str(tag)
    when = datetime.fromtimestamp(tag.seconds, UTC).replace(microsecond=tag.useconds)
    return when.strftime("%Y-%m-%dT%H:%M:%S.%fZ" if date else "%H:%M:%S.%fZ")


def event_text(record: EventRecord, *, date: bool = True) -> Text:
    """``12.300000 ACTIVITY_HI signalGen.Toggled: Signal generation running: False`` (virtual
    clock), ``2026-12-17T05:06:39.300000Z ACTIVITY_HI ...`` (real clock; see :func:`time_text`)."""
    text = Text()
    text.append(f"{time_text(record.time, date=date)} ", style="dim")
    text.append(f"{record.severity.name:<11} ", style=SEVERITY_STYLES[record.severity])
    text.append(f"{record.instance}.{record.name}: ", style="bold")
    text.append(record.text)
    return text


MIN_MESSAGE = 30  # fewer columns than this after the name: continuation lines go under the name
MIN_UNDER_NAME = 20
_WORD = re.compile(r"\S+")


def _fit(text: str, columns: int) -> int:
    """How many characters of ``text`` to put on a line of ``columns`` cells (at least one): up to
    its last ``.`` that fits (``resCapExecutor.`` ``SHOW_TRANSITION``), else its last ``/``, ``_``
    or ``,``, else as many as fit."""
    used = 0
    for i, ch in enumerate(text):
        used += cell_len(ch)
        if used > columns:
            for mark in "./_,":  # in this order: a name breaks at its instance first
                cut = text.rfind(mark, 0, i) + 1
                if cut > 0:
                    return cut
            return max(1, i)
    return len(text)


def wrap_hanging(text: Text, width: int, indent: int) -> list[Text]:
    """``text`` in lines of at most ``width`` cells, broken between words; every line after the
    first starts with ``indent`` spaces. A word longer than a line is folded; a newline breaks."""
    width = max(1, width)
    indent = indent if 0 <= indent < width else 0
    plain = text.plain
    lines: list[Text] = []
    start = end = -1  # the slice of ``text`` on the line being filled (-1: nothing yet)
    used = 0

    def room() -> int:
        return width if not lines else width - indent

    def close() -> None:
        nonlocal start, used
        lines.append(text[start:end] if start >= 0 else Text())
        start, used = -1, 0

    lead = min(len(plain) - len(plain.lstrip(" ")), width - 1)
    if lead:  # leading spaces are kept: they indent the first line
        start, end, used = 0, lead, lead
    for m in _WORD.finditer(plain):
        s, e = m.span()
        if start >= 0:
            gap = plain[end:s]
            words = cell_len(gap) + cell_len(plain[s:e])
            if "\n" not in gap and used + words <= room():
                end, used = e, used + words
                continue
            close()
        while cell_len(plain[s:e]) > room():  # a word wider than a line: fold it
            cut = s + _fit(plain[s:e], room())
            start, end = s, cut
            close()
            s = cut
        start, end, used = s, e, cell_len(plain[s:e])
    if start >= 0 or not lines:
        close()
    return [line if i == 0 else Text(" " * indent) + line for i, line in enumerate(lines)]


class Wrapped(abc.ABC):
    """A renderable of lines that fit the width it is rendered at (:meth:`lines`); a line that
    would not is folded by rich rather than cut."""

    @abc.abstractmethod
    def lines(self, width: int) -> list[Text]:
        """The lines of this renderable at ``width`` columns."""

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        for line in self.lines(options.max_width):
            line.end, line.no_wrap, line.overflow = "\n", False, "fold"
            yield line


class EventLine(Wrapped):
    """An event as the console shows it: ``TIME SEVERITY instance.NAME: message``, wrapped at the
    width it is rendered in, continuation lines under the message (or under the name, when the
    message would have fewer than :data:`MIN_MESSAGE` columns beside the name)."""

    def __init__(self, record: EventRecord, *, date: bool = False) -> None:
        self.record = record
        self.date = date

    def text(self) -> Text:
        return event_text(self.record, date=self.date)

    def indent(self, width: int) -> int:
        """The column continuation lines start at, for this ``width``."""
        stamp = cell_len(time_text(self.record.time, date=self.date)) + 1
        name_at = stamp + len(f"{self.record.severity.name:<11} ")
        message_at = name_at + cell_len(f"{self.record.instance}.{self.record.name}: ")
        if width - message_at >= MIN_MESSAGE:
            return message_at
        if width - name_at >= MIN_UNDER_NAME:
            return name_at
        return 2 if width > MIN_UNDER_NAME else 0

    def lines(self, width: int) -> list[Text]:
        return wrap_hanging(self.text(), width, self.indent(width))

    def __rich_measure__(self, console: Console, options: ConsoleOptions) -> Measurement:
        return Measurement(MIN_UNDER_NAME, cell_len(self.text().plain))


# ---------------------------------------------------------------------- telemetry values
def type_name(annotation: Any) -> str:
    """The F Prime name of a dictionary type (``F32``, ``string size 40``, ``SignalType``)."""
    try:
        t = fw_type_of(annotation)
    except TypeError:
        return getattr(annotation, "__name__", str(annotation))
    return f"string size {t.size}" if t.is_string else t.name


def _float_text(value: float, digits: int) -> str:
    shown = f"{value:.{digits}g}"
    if shown.lstrip("-").isdigit():  # 1.0 reads 1.0, not 1
        shown += ".0"
    return shown


def value_text(value: Any, annotation: Any = None, fmt: str | None = None) -> str:
    """A telemetry value as a person reads it, by its type: floats with the channel's ``fmt``
    (an F Prime format, ``{.3f}``) or 7 significant digits for F32, 12 for F64; integers as
    integers (or by ``fmt``); enums by name; bools ``true``/``false``; strings in full; arrays
    element by element."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, enum.Enum):
        return value.name
    if isinstance(value, str):
        return value
    if isinstance(value, list | tuple):
        return "[" + ", ".join(value_text(v, None, fmt) for v in value) + "]"
    name = type_name(annotation) if annotation is not None else ""
    if fmt and isinstance(value, int | float):
        try:
            return python_format(fmt).format(value)
        except (ValueError, TypeError):
            pass
    if isinstance(value, float):
        return _float_text(value, 7 if name == "F32" else 12)
    if isinstance(value, int) and name in ("F32", "F64"):
        return _float_text(float(value), 7 if name == "F32" else 12)
    return str(value)
