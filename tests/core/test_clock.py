"""Clocks: the virtual clock wakes sleepers in deadline order; autojump runs to the next deadline;
time tags (workstation time) are Unix time on the real clock, epoch + seconds on a virtual one."""

from __future__ import annotations

import asyncio
import time

from fprimepy import RealClock, VirtualClock


async def test_virtual_clock_wakes_sleepers_in_deadline_order_fifo_among_equals() -> None:
    clock = VirtualClock()
    woke: list[tuple[str, float]] = []

    async def sleeper(name: str, t: float) -> None:
        await clock.sleep_until(t)
        woke.append((name, clock.now()))

    tasks = [
        asyncio.create_task(sleeper(n, t))
        for n, t in (("c", 3.0), ("a", 1.0), ("b", 3.0), ("d", 9.0))
    ]
    await clock.advance(5.0)
    assert woke == [("a", 1.0), ("c", 3.0), ("b", 3.0)]
    assert clock.now() == 5.0
    await clock.advance(4.0)
    assert woke[-1] == ("d", 9.0)
    await asyncio.gather(*tasks)


async def test_consequences_of_a_wake_up_happen_before_the_next_deadline() -> None:
    clock = VirtualClock()
    log: list[str] = []

    async def chain() -> None:
        await clock.sleep(1.0)
        log.append(f"first at {clock.now()}")
        await clock.sleep(1.0)
        log.append(f"second at {clock.now()}")

    task = asyncio.create_task(chain())
    await clock.advance(10.0)
    assert log == ["first at 1.0", "second at 2.0"]
    await task


async def test_autojump_moves_time_whenever_everything_waits() -> None:
    clock = VirtualClock(autojump=True)
    jumper = asyncio.create_task(clock.run_autojump())
    await clock.sleep(3600.0)
    assert clock.now() == 3600.0
    jumper.cancel()
    await asyncio.gather(jumper, return_exceptions=True)


async def test_real_clock_starts_near_zero_and_sleeps() -> None:
    clock = RealClock()
    start = clock.now()
    await clock.sleep(0.01)
    assert 0.0 <= start < clock.now()


async def test_real_clock_workstation_time_is_unix_time() -> None:
    clock = RealClock()
    before = time.time()
    first = clock.workstation_time()
    after = time.time()
    assert before - 0.01 <= first <= after + 0.01
    assert before - 0.01 <= clock.epoch <= after + 0.01
    await asyncio.sleep(0.05)
    later = clock.workstation_time()
    assert later - first >= 0.04
    assert abs(later - time.time()) < 0.01


async def test_virtual_clock_workstation_time_is_its_epoch_plus_virtual_seconds() -> None:
    assert VirtualClock().epoch == 0.0
    clock = VirtualClock(epoch=1_800_000_000.0)
    await clock.advance(2.5)
    assert clock.now() == 2.5
    assert clock.workstation_time() == 1_800_000_002.5


async def test_virtual_time_waits_for_work_off_the_loop() -> None:
    """``to_thread`` work takes no virtual time: ``advance`` passes no deadline before it returns,
    however long it takes on the machine, so the order of events does not depend on it."""
    import threading

    clock = VirtualClock()
    release = threading.Event()
    log: list[str] = []

    async def reader() -> None:
        data = await clock.to_thread(lambda: release.wait(5.0) and "data")
        log.append(f"read {data} at {clock.now()}")

    async def ticker() -> None:
        await clock.sleep(1.0)
        log.append(f"tick at {clock.now()}")

    tasks = [asyncio.create_task(reader()), asyncio.create_task(ticker())]
    await asyncio.sleep(0)
    advancing = asyncio.create_task(clock.advance(2.0))
    await asyncio.sleep(0.1)  # the loop runs meanwhile; time does not
    assert clock.busy == 1 and clock.now() == 0.0 and log == [] and not advancing.done()
    release.set()
    await advancing
    assert log == ["read data at 0.0", "tick at 1.0"]
    assert clock.now() == 2.0 and clock.busy == 0
    await asyncio.gather(*tasks)


async def test_autojump_waits_for_work_off_the_loop() -> None:
    import threading

    clock = VirtualClock(autojump=True)
    release = threading.Event()
    jumper = asyncio.create_task(clock.run_autojump())
    sleeper = asyncio.create_task(clock.sleep(10.0))
    work = asyncio.create_task(clock.to_thread(release.wait, 5.0))
    await asyncio.sleep(0.1)
    assert clock.now() == 0.0 and not sleeper.done()
    release.set()
    assert await work is True
    await sleeper
    assert clock.now() == 10.0
    jumper.cancel()
    await asyncio.gather(jumper, return_exceptions=True)


async def test_to_thread_on_the_real_clock_keeps_the_loop_running() -> None:
    clock = RealClock()
    ticks = 0

    async def tick() -> None:
        nonlocal ticks
        while True:
            await asyncio.sleep(0.01)
            ticks += 1

    ticker = asyncio.create_task(tick())
    await clock.to_thread(time.sleep, 0.2)
    ticker.cancel()
    await asyncio.gather(ticker, return_exceptions=True)
    assert ticks >= 5
