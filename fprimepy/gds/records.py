"""How events look on a terminal: one line each, coloured by severity, time-tagged for a person.

Time tags are workstation time (Unix seconds; see :mod:`fprimepy.core.clock`), shown by
:func:`time_text` as UTC (``2026-12-17T05:06:39.000123Z``, the form a sequence file takes for an
absolute time). A tag before 1971 comes from a clock without an epoch (a virtual clock's default,
as in tests and simulations): it is shown as seconds since the start, ``12.300000``. The live
console's panes, which are narrow, leave out the date (``05:06:39.000123Z``).
"""

from __future__ import annotations

from datetime import UTC, datetime

from rich.text import Text

from fprimepy.core.fw import EventRecord, Severity, Time

__all__ = ("SEVERITY_STYLES", "event_text", "time_text")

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
