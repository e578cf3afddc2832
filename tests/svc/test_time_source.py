"""The time source: events are time-tagged with workstation time (base 2), Unix time on the real
clock as F Prime's ``Svc.PosixTime`` gives, the clock's epoch plus virtual seconds otherwise."""

from __future__ import annotations

import time
from pathlib import Path

from fprimepy import CmdResponse, EventRecord, RealClock, VirtualClock
from tests.gds.gdskit import ref_deployment


async def test_events_on_the_real_clock_are_tagged_with_unix_time(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path, RealClock())
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    before = time.time()
    async with dep.running():
        assert await dep.command("counter.Counter_Set", ["5"]) is CmdResponse.OK
    after = time.time()
    [count_set] = [e for e in seen if e.name == "CountSet"]
    assert count_set.time.base == 2  # TB_WORKSTATION_TIME
    assert before - 0.01 <= float(count_set.time) <= after + 0.01
    assert all(before - 0.01 <= float(e.time) <= after + 0.01 for e in seen)


async def test_events_on_a_virtual_clock_are_tagged_with_its_epoch_plus_virtual_seconds(
    tmp_path: Path,
) -> None:
    clock = VirtualClock(epoch=1_800_000_000.0)
    dep = ref_deployment(tmp_path, clock)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        await clock.advance(2.0)
        assert await dep.command("counter.Counter_Set", ["5"]) is CmdResponse.OK
    [count_set] = [e for e in seen if e.name == "CountSet"]
    assert float(count_set.time) == 1_800_000_002.0 and count_set.time.base == 2
