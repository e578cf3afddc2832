"""Run logs: every event, telemetry update and command of a console run, as JSON lines.

A log folder holds ``events.jsonl``, ``telemetry.jsonl`` and ``commands.jsonl``; each line is one
record, flushed as it is written, so a run that ends abruptly keeps what it saw. ``time`` is the
record's time tag in seconds (Unix time on the real clock; see :mod:`fprimepy.core.clock`), a
command's the deployment's time when it was sent.
``fprimepy log show DIR`` reads them back with the console's filters (:class:`EventFilter`).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from fprimepy.core.fw import CmdResponse, EventRecord, Severity, Time, TlmRecord
from fprimepy.errors import InputError, Location

__all__ = ("EventFilter", "RunLog", "read_events", "read_jsonl")


def _plain(value: Any) -> Any:
    return getattr(value, "name", value)


@dataclass
class EventFilter:
    """Which events to show: by component (instance), by minimum severity, by text."""

    components: set[str] = field(default_factory=set)
    severity: Severity | None = None  # show this severity and more severe ones
    search: str = ""

    def accepts(self, record: EventRecord) -> bool:
        if self.components and record.instance not in self.components:
            return False
        if self.severity is not None and record.severity > self.severity:
            return False
        return not (
            self.search
            and self.search.lower() not in f"{record.qualified_name} {record.text}".lower()
        )

    def describe(self) -> str:
        parts = []
        if self.components:
            parts.append("component " + ",".join(sorted(self.components)))
        if self.severity is not None:
            parts.append(f"severity <= {self.severity.name}")
        if self.search:
            parts.append(f"text {self.search!r}")
        return "; ".join(parts) or "none"


class RunLog:
    """Appends the records of one run to a folder."""

    def __init__(self, folder: Path | str) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self._files: dict[str, IO[str]] = {
            name: (self.folder / f"{name}.jsonl").open("a", encoding="utf-8")
            for name in ("events", "telemetry", "commands")
        }

    def _write(self, name: str, entry: dict[str, Any]) -> None:
        f = self._files.get(name)
        if f is not None:
            f.write(json.dumps(entry) + "\n")
            f.flush()

    def event(self, record: EventRecord) -> None:
        self._write(
            "events",
            {
                "time": float(record.time),
                "id": record.id,
                "component": record.instance,
                "event": record.name,
                "severity": record.severity.name,
                "args": [_plain(a) for a in record.args],
                "text": record.text,
            },
        )

    def telemetry(self, record: TlmRecord) -> None:
        self._write(
            "telemetry",
            {
                "time": float(record.time),
                "id": record.id,
                "channel": record.qualified_name,
                "value": _plain(record.value),
            },
        )

    def command(self, name: str, args: list[Any], response: CmdResponse | None, at: float) -> None:
        self._write(
            "commands",
            {
                "time": at,
                "command": name,
                "args": [_plain(a) for a in args],
                "response": response.name if response is not None else None,
            },
        )

    def close(self) -> None:
        for f in self._files.values():
            f.close()
        self._files.clear()


def read_jsonl(path: Path) -> Iterator[tuple[int, dict[str, Any]]]:
    """``(line number, entry)`` of each line of a JSON-lines file (missing file: nothing).

    Raises:
        InputError: for a line that is not a JSON object.
    """
    if not path.exists():
        return
    with path.open(encoding="utf-8") as f:
        for number, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                entry = json.loads(line)
            except json.JSONDecodeError as exc:
                raise InputError(
                    f"not a JSON line: {exc.msg}", Location(str(path), number, exc.colno)
                ) from None
            if not isinstance(entry, dict):
                raise InputError("a log line must be a JSON object", Location(str(path), number, 1))
            yield number, entry


def read_events(folder: Path) -> Iterator[EventRecord]:
    """The events of a run log, as records (arguments as logged: enum values by name)."""
    path = folder / "events.jsonl"
    for number, e in read_jsonl(path):
        try:
            severity = Severity[e["severity"]]
            t = float(e["time"])
            yield EventRecord(
                int(e.get("id", 0)),
                str(e["component"]),
                str(e["event"]),
                severity,
                Time.from_float(t),
                tuple(e.get("args", ())),
                str(e.get("text", "")),
            )
        except (KeyError, ValueError, TypeError) as exc:
            raise InputError(f"bad event entry: {exc}", Location(str(path), number, 1)) from None
