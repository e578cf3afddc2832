"""How events look on a terminal: one line each, coloured by severity."""

from __future__ import annotations

from rich.text import Text

from fprimepy.core.fw import EventRecord, Severity

__all__ = ("SEVERITY_STYLES", "event_text")

SEVERITY_STYLES: dict[Severity, str] = {
    Severity.FATAL: "bold white on red",
    Severity.WARNING_HI: "bold red",
    Severity.WARNING_LO: "yellow",
    Severity.COMMAND: "cyan",
    Severity.ACTIVITY_HI: "green",
    Severity.ACTIVITY_LO: "default",
    Severity.DIAGNOSTIC: "dim",
}


def event_text(record: EventRecord) -> Text:
    """``12.300000 ACTIVITY_HI signalGen.Toggled: Signal generation running: False``."""
    text = Text()
    text.append(f"{record.time} ", style="dim")
    text.append(f"{record.severity.name:<11} ", style=SEVERITY_STYLES[record.severity])
    text.append(f"{record.instance}.{record.name}: ", style="bold")
    text.append(record.text)
    return text
