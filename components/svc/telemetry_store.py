"""The telemetry store (F Prime's ``Svc.TlmChan``): the latest value of every channel, and history.

On each ``Run`` tick it sends the channels updated since the last tick out of ``pktSend``. Given a log
folder, it appends every update to ``telemetry.jsonl`` there, written through line by line (as the
event logger's ``events.jsonl``), so that a process killed with SIGKILL loses nothing it stored.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fprimepy import PassiveComponent, Sched, guarded_input, output, sync_input
from fprimepy.components.svc.event_logger import LogFile
from fprimepy.core.fw import Tlm, TlmRecord

__all__ = ("TelemetryStore",)


class TelemetryStore(PassiveComponent):
    """Stores telemetry by channel."""

    pktSend = output(Tlm)

    def __init__(
        self, name: str, *, history: int = 1000, log_dir: str | None = None, **kwargs: Any
    ) -> None:
        super().__init__(name, **kwargs)
        self.latest: dict[str, TlmRecord] = {}
        self._history: dict[str, deque[TlmRecord]] = {}
        self._history_size = history
        self._changed: dict[str, TlmRecord] = {}
        self._subscribers: list[Callable[[TlmRecord], None]] = []
        self.log_dir = Path(log_dir) if log_dir else None
        self._file: LogFile | None = None

    def setup(self) -> None:
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            self._file = LogFile(self.log_dir / "telemetry.jsonl")

    def subscribe(self, callback: Callable[[TlmRecord], None]) -> None:
        self._subscribers.append(callback)

    @guarded_input(Tlm)
    def tlmRecv(self, index: int, record: TlmRecord) -> None:
        name = record.qualified_name
        self.latest[name] = record
        history = self._history.get(name)
        if history is None:
            history = self._history[name] = deque(maxlen=self._history_size)
        history.append(record)
        self._changed[name] = record
        if self._file is not None:
            value = getattr(record.value, "name", record.value)
            self._file.write({"time": float(record.time), "channel": name, "value": value})
        for callback in self._subscribers:
            callback(record)

    @sync_input(Sched)
    def Run(self, index: int, context: int) -> None:
        changed, self._changed = self._changed, {}
        if self.pktSend.is_connected():
            for record in changed.values():
                self.pktSend(record)

    def value(self, channel: str) -> Any:
        """The latest value of ``instance.Channel``.

        Raises:
            KeyError: if the channel was never written.
        """
        return self.latest[channel].value

    def history(self, channel: str) -> list[TlmRecord]:
        return list(self._history.get(channel, ()))

    def shutdown(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
