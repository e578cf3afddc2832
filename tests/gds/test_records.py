"""How time tags read on a terminal: Unix time tags as UTC dates, tags of an epoch-less clock as
seconds since the start."""

from __future__ import annotations

from fprimepy import EventRecord, Severity, Time
from fprimepy.gds.records import event_text, time_text


def test_a_unix_time_tag_is_shown_as_utc() -> None:
    tag = Time(1_797_483_999, 300_001)  # 2026-12-17T05:06:39.300001Z
    assert time_text(tag) == "2026-12-17T05:06:39.300001Z"
    assert time_text(tag, date=False) == "05:06:39.300001Z"
    assert time_text(1_797_483_999.5) == "2026-12-17T05:06:39.500000Z"


def test_a_tag_of_a_clock_without_epoch_or_of_another_base_is_shown_as_seconds() -> None:
    assert time_text(Time(12, 300_000)) == "12.300000"
    assert time_text(Time(1_797_483_999, 0, base=1)) == "1797483999.000000"  # TB_PROC_TIME
    assert time_text(1.0) == "1.000000"


def test_an_event_line_starts_with_its_readable_time_tag() -> None:
    record = EventRecord(
        0x1201,
        "counter",
        "CountSet",
        Severity.ACTIVITY_HI,
        Time(1_797_483_999, 0),
        (7,),
        "Count set to 7",
    )
    assert event_text(record).plain == (
        "2026-12-17T05:06:39.000000Z ACTIVITY_HI counter.CountSet: Count set to 7"
    )
