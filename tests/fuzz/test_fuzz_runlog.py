"""Fuzzing the run-log reader (``fprimepy.gds.runlog``'s public readers): any lines, any bytes,
any JSON in ``events.jsonl`` read as records or refused with an InputError, never another
exception, never a hang."""

from __future__ import annotations

import json
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fprimepy.errors import InputError
from fprimepy.gds.runlog import read_events, read_jsonl
from tests.fuzz.budget import bounded, fuzz

GOOD = {
    "time": 1.5,
    "component": "counter",
    "event": "Counter_Milestone",
    "severity": "ACTIVITY_HI",
    "id": 4608,
    "args": [3],
    "text": "count reached 3",
}
VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(2**70), 2**70)
    | st.floats()
    | st.text(max_size=12)
    | st.sampled_from(["ACTIVITY_HI", "WARNING_HI", "FATAL", "inf", "nan", "-1"]),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=3)
    ),
    max_leaves=8,
)
ENTRIES = st.dictionaries(st.sampled_from(sorted(GOOD)), VALUES, max_size=7).map(
    lambda changed: {**GOOD, **changed}
) | st.dictionaries(st.sampled_from(sorted(GOOD)), VALUES, max_size=7)


def _line(entry: Any) -> bytes:
    return json.dumps(entry, allow_nan=True).encode() + b"\n"


LINES = st.one_of(
    ENTRIES.map(_line),
    VALUES.map(_line),
    st.binary(max_size=60).map(lambda b: b + b"\n"),
    st.integers(1, 3000).map(lambda n: b"[" * n + b"\n"),
    st.just(_line(GOOD)[:-5]),  # a line cut short by kill -9
)


@pytest.fixture(scope="module")
def folder() -> Iterator[Path]:
    with tempfile.TemporaryDirectory() as name:
        yield Path(name)


def _read(folder: Path, data: bytes) -> None:
    for name in ("events", "telemetry", "commands"):
        (folder / f"{name}.jsonl").write_bytes(data)
    with bounded(20):
        try:
            records = list(read_events(folder))
            for name in ("telemetry", "commands"):
                list(read_jsonl(folder / f"{name}.jsonl"))
        except InputError:
            return
    for record in records:
        assert isinstance(record.instance, str)


@fuzz
@given(st.lists(LINES, max_size=8).map(b"".join))
def test_any_log_lines_read_or_are_an_input_error(folder: Path, data: bytes) -> None:
    _read(folder, data)


@fuzz
@given(st.binary(max_size=400))
def test_any_log_bytes_read_or_are_an_input_error(folder: Path, data: bytes) -> None:
    _read(folder, data)
