"""Rendering of runtime records for terminals (shared by ``fprimepy run`` and the ground system)."""

from fprimepy.console.records import SEVERITY_STYLES, event_text, time_text

__all__ = ("SEVERITY_STYLES", "event_text", "time_text")
