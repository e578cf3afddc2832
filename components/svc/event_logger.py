"""The event logger (F Prime's ``Svc.ActiveLogger`` / ``EventManager``).

Keeps the latest events, forwards each one out of ``eventOut`` (to a ground link) and to Python
subscribers (a console), and, given a log folder, appends them to ``events.jsonl`` there, one line
each, written through to the file as it is logged (line buffering: one small ``write``, a few
microseconds), so that a process killed with SIGKILL loses no event it had logged.
"""

from __future__ import annotations

import contextlib
import json
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from fprimepy import ActiveComponent, Severity, async_input, command, output
from fprimepy.core.fw import EventRecord, Log
from fprimepy.files import open_append

__all__ = ("EventLogger", "LogFile", "event_to_json")


class LogFile:
    """A JSON-lines log file, written through line by line (line buffering: one small ``write``
    each, a few microseconds), so that what was written survives the process being killed. It
    refuses a path that is not a regular file (a FIFO, a device). After a failed write (a full disk)
    it stops writing, raising that failure once."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._file: IO[str] | None = open_append(path)

    def write(self, entry: dict[str, Any]) -> None:
        if self._file is None:
            return
        line = json.dumps(entry) + "\n"
        try:
            self._file.write(line)
        except OSError:
            self.close()
            raise

    def close(self) -> None:
        f, self._file = self._file, None
        if f is not None:
            with contextlib.suppress(OSError):
                f.close()


def event_to_json(record: EventRecord) -> dict[str, Any]:
    return {
        "time": float(record.time),
        "id": record.id,
        "component": record.instance,
        "event": record.name,
        "severity": record.severity.name,
        "args": [getattr(a, "name", a) for a in record.args],
        "text": record.text,
    }


class EventLogger(ActiveComponent):
    """Receives every event of the deployment."""

    eventOut = output(Log)

    def __init__(
        self, name: str, *, history: int = 10_000, log_dir: str | None = None, **kwargs: Any
    ) -> None:
        super().__init__(name, **kwargs)
        self.history: deque[EventRecord] = deque(maxlen=history)
        self.log_dir = Path(log_dir) if log_dir else None
        self.filtered: set[Severity] = set()
        self._subscribers: list[Callable[[EventRecord], None]] = []
        self._file: LogFile | None = None

    def subscribe(self, callback: Callable[[EventRecord], None]) -> None:
        """Call ``callback`` with every event the logger receives, in order."""
        self._subscribers.append(callback)

    def setup(self) -> None:
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            self._file = LogFile(self.log_dir / "events.jsonl")

    @async_input(Log, queue_full="block")
    def logRecv(self, index: int, record: EventRecord) -> None:
        if record.severity in self.filtered:
            return
        self.history.append(record)
        if self._file is not None:
            self._file.write(event_to_json(record))
        if self.eventOut.is_connected():
            self.eventOut(record)
        for callback in self._subscribers:
            callback(record)

    @command(opcode=0)
    def SET_EVENT_FILTER(self, severity: Severity, enabled: bool) -> None:
        """Let events of ``severity`` through (``enabled``) or drop them."""
        if enabled:
            self.filtered.discard(severity)
        else:
            self.filtered.add(severity)

    def shutdown(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
