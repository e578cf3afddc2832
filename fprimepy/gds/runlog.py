"""Run logs: every event, telemetry update and command of a console run, as JSON lines.

A log folder holds ``events.jsonl``, ``telemetry.jsonl`` and ``commands.jsonl``; each line is one
record, flushed as it is written, so a run that ends abruptly keeps what it saw. ``time`` is the
record's time tag in seconds (Unix time on the real clock; see :mod:`fprimepy.core.clock`), a
command's the deployment's time when it was sent.
``fprimepy log show DIR`` reads them back with the console's filters (:class:`EventFilter`).

Reading never trusts a log: a damaged line (not UTF-8, not a JSON object, nested deeper than
:data:`MAX_DEPTH`, longer than :data:`MAX_LINE_BYTES`, or an entry without the fields it needs, or
with a time that is not a finite time tag) is skipped and counted in a :class:`Damage`, and the
readers go on with the next line; a killed run's last line may be half-written.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from fprimepy.core.fw import CmdResponse, EventRecord, Severity, Time, TlmRecord
from fprimepy.files import open_read

__all__ = (
    "MAX_DEPTH",
    "MAX_LINE_BYTES",
    "Damage",
    "EventFilter",
    "RunLog",
    "log_time",
    "read_events",
    "read_jsonl",
)

MAX_LINE_BYTES = 1 << 20  # a longer line is damaged
MAX_DEPTH = 100  # JSON nested deeper than this is damaged
_LATEST_TIME = float(2**32)  # time tags are U32 seconds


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


@dataclass
class Damage:
    """The damaged lines the readers skipped: how many, and where the first one was and why."""

    count: int = 0
    first: str | None = None

    def add(self, path: Path, number: int, reason: str) -> None:
        self.count += 1
        if self.first is None:
            self.first = f"{path}:{number}: {reason}"

    def summary(self) -> str | None:
        """``skipped 2 damaged lines (first: DIR/events.jsonl:7: not JSON)``, or ``None``."""
        if not self.count:
            return None
        return f"skipped {self.count} damaged lines (first: {self.first})"


def _lines(f: IO[bytes]) -> Iterator[bytes | None]:
    """The file's lines; ``None`` for one longer than :data:`MAX_LINE_BYTES` (read past, not kept)."""
    while True:
        line = f.readline(MAX_LINE_BYTES + 1)
        if not line:
            return
        if len(line) <= MAX_LINE_BYTES or line.endswith(b"\n"):
            yield line
            continue
        while line and not line.endswith(b"\n"):
            line = f.readline(MAX_LINE_BYTES)
        yield None


def _too_deep(value: Any) -> bool:
    todo: list[tuple[Any, int]] = [(value, 1)]
    while todo:
        item, depth = todo.pop()
        if isinstance(item, dict):
            children: Any = item.values()
        elif isinstance(item, list):
            children = item
        else:
            continue
        if depth > MAX_DEPTH:
            return True
        todo.extend((child, depth + 1) for child in children)
    return False


def _entry(raw: bytes) -> dict[str, Any] | str:
    """The JSON object of a line, or why the line is damaged."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        return f"not UTF-8 (byte {exc.start + 1})"
    try:
        entry = json.loads(text)
    except json.JSONDecodeError as exc:
        return f"not JSON: {exc.msg} (column {exc.colno})"
    except RecursionError:
        return f"nested deeper than {MAX_DEPTH}"
    except ValueError as exc:  # an integer of more than 4300 digits
        return f"not JSON that can be read: {str(exc)[:60]}"
    if not isinstance(entry, dict):
        return "not a JSON object"
    if _too_deep(entry):
        return f"nested deeper than {MAX_DEPTH}"
    return entry


def read_jsonl(path: Path, damage: Damage | None = None) -> Iterator[tuple[int, dict[str, Any]]]:
    """``(line number, entry)`` of each JSON object line of a JSON-lines file (missing file:
    nothing); a damaged line is skipped and counted in ``damage``.

    Raises:
        FileRefusedError: if ``path`` is not a regular file (a folder, a FIFO) or is unreadable.
    """
    if not path.exists():
        return
    damage = damage if damage is not None else Damage()
    with open_read(path) as f:
        for number, raw in enumerate(_lines(f), start=1):
            if raw is None:
                damage.add(path, number, f"longer than {MAX_LINE_BYTES} bytes")
                continue
            if not raw.strip():
                continue
            entry = _entry(raw)
            if isinstance(entry, str):
                damage.add(path, number, entry)
                continue
            yield number, entry


def log_time(value: Any) -> float | None:
    """A logged time as seconds, or ``None`` if it is not a number a time tag can carry (a
    string, NaN, infinite, negative, 2**32 s or more)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    try:
        t = float(value)
    except OverflowError:  # an integer beyond any float
        return None
    return t if math.isfinite(t) and 0 <= t < _LATEST_TIME else None


def read_events(folder: Path, damage: Damage | None = None) -> Iterator[EventRecord]:
    """The events of a run log, as records (arguments as logged: enum values by name); an entry
    without a known severity, a time, a component and an event name is damaged (skipped and
    counted in ``damage``).

    Raises:
        FileRefusedError: if ``events.jsonl`` is not a regular file or is unreadable.
    """
    damage = damage if damage is not None else Damage()
    path = folder / "events.jsonl"
    for number, e in read_jsonl(path, damage):
        reason = _bad_event(e)
        if reason is not None:
            damage.add(path, number, f"bad event entry: {reason}")
            continue
        t = log_time(e["time"])
        assert t is not None
        ident = e.get("id", 0)
        yield EventRecord(
            ident,
            e["component"],
            e["event"],
            Severity[e["severity"]],
            Time.from_float(t),
            tuple(e.get("args", ())),
            e.get("text", ""),
        )


def _bad_event(e: dict[str, Any]) -> str | None:
    for key in ("time", "component", "event", "severity"):
        if key not in e:
            return f"no {key!r}"
    if log_time(e["time"]) is None:
        return f"time {str(e['time'])[:40]!r} is not a time tag"
    if not isinstance(e["severity"], str) or e["severity"] not in Severity.__members__:
        return f"unknown severity {str(e['severity'])[:40]!r}"
    for key in ("component", "event", "text"):
        if not isinstance(e.get(key, ""), str):
            return f"{key!r} is not a string"
    ident = e.get("id", 0)
    if isinstance(ident, bool) or not isinstance(ident, int) or not 0 <= ident < 2**32:
        return "'id' is not a U32"
    if not isinstance(e.get("args", []), list):
        return "'args' is not a list"
    return None
