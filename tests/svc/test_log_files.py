"""The event logger's and the telemetry store's log files: written through line by line (what a
killed process had logged is in the file), and never a FIFO or a device (issue #14)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from fprimepy import EventRecord, InputError, Severity, Time, TlmRecord
from fprimepy.components.svc import EventLogger, TelemetryStore
from fprimepy.testing import ComponentHarness


def _event(n: int) -> EventRecord:
    return EventRecord(0x101, "cmdDisp", "NoOpReceived", Severity.ACTIVITY_HI, Time(n, 0), (), "")


def test_each_event_is_in_events_jsonl_as_soon_as_it_is_logged(tmp_path: Path) -> None:
    h = ComponentHarness(EventLogger, init={"log_dir": str(tmp_path)})
    path = tmp_path / "events.jsonl"
    for n in range(3):
        h.invoke("logRecv", 0, _event(n))
        h.dispatch_all()
        # read by another file object, without any flush or close of the logger's
        lines = path.read_text().splitlines()
        assert [json.loads(line)["time"] for line in lines] == [float(i) for i in range(n + 1)]
    h.component.shutdown()


def test_each_telemetry_update_is_in_telemetry_jsonl_as_soon_as_it_is_stored(
    tmp_path: Path,
) -> None:
    h = ComponentHarness(TelemetryStore, init={"log_dir": str(tmp_path)})
    h.invoke("tlmRecv", 0, TlmRecord(0x1200, "counter", "Count", Time(1, 0), 7))
    (line,) = (tmp_path / "telemetry.jsonl").read_text().splitlines()
    assert json.loads(line) == {"time": 1.0, "channel": "counter.Count", "value": 7}
    h.component.shutdown()


@pytest.mark.parametrize("cls", [EventLogger, TelemetryStore])
def test_a_log_file_that_is_a_fifo_is_refused_without_blocking(
    tmp_path: Path, cls: type[EventLogger] | type[TelemetryStore]
) -> None:
    readers = []
    for name in ("events.jsonl", "telemetry.jsonl"):
        os.mkfifo(tmp_path / name)
        # a reader, so that even a blocking open for writing returns (instead of hanging the test)
        readers.append(os.open(tmp_path / name, os.O_RDONLY | os.O_NONBLOCK))
    try:
        with pytest.raises(InputError, match=r"jsonl: not a regular file \(a FIFO\)"):
            ComponentHarness(cls, init={"log_dir": str(tmp_path)})
    finally:
        for fd in readers:
            os.close(fd)
