"""The uplink gate: per-connection in-flight bound, the dispatcher's room, turns, closing."""

from __future__ import annotations

import asyncio

import pytest

from fprimepy.gds.uplink import GateClosed, Lane, UplinkGate


class Room:
    """A dispatcher queue of ``capacity`` places, filled by admitted commands."""

    def __init__(self, capacity: int) -> None:
        self.capacity = capacity
        self.queued = 0
        self._space = asyncio.Event()

    def room(self) -> int:
        return self.capacity - self.queued

    async def wait_room(self) -> None:
        while self.queued >= self.capacity:
            self._space.clear()
            await self._space.wait()

    def take(self, n: int = 1) -> None:
        """The dispatcher takes ``n`` queued commands."""
        self.queued -= n
        self._space.set()


async def turns() -> None:
    for _ in range(5):
        await asyncio.sleep(0)


async def test_a_lane_is_admitted_up_to_its_bound_then_waits_for_an_answer() -> None:
    gate = UplinkGate(in_flight=3)
    lane = gate.lane()
    for _ in range(3):
        assert gate.try_admit(lane)
    assert not gate.try_admit(lane)
    waiting = asyncio.ensure_future(gate.admit(lane))
    await turns()
    assert not waiting.done() and gate.waiting == 1
    gate.done(lane)
    await turns()
    assert waiting.done() and lane.in_flight == 3 and gate.waiting == 0


async def test_nothing_is_admitted_while_the_dispatchers_queue_is_full() -> None:
    queue = Room(2)
    gate = UplinkGate(in_flight=10, room=queue.room, wait_room=queue.wait_room)
    lane = gate.lane()
    for _ in range(2):
        await gate.admit(lane)
        queue.queued += 1  # the caller queues its command
    admitted: list[int] = []

    async def send(n: int) -> None:
        await gate.admit(lane)
        queue.queued += 1
        admitted.append(n)

    task = asyncio.ensure_future(asyncio.gather(send(1), send(2), send(3)))
    await turns()
    assert admitted == [] and queue.queued == 2
    queue.take()  # one place: one command, not three
    await turns()
    assert admitted == [1] and queue.queued == 2
    queue.take(2)
    await turns()
    assert admitted == [1, 2, 3] and queue.queued == 2
    await task


async def test_connections_take_turns_so_a_flood_does_not_starve_another_command() -> None:
    queue = Room(1)
    gate = UplinkGate(in_flight=100, room=queue.room, wait_room=queue.wait_room)
    flood, other = gate.lane(), gate.lane()
    order: list[str] = []
    stop = asyncio.Event()

    async def sender(lane: Lane, name: str, count: int) -> None:
        for _ in range(count):
            if stop.is_set():
                return
            await gate.admit(lane)
            queue.queued += 1
            order.append(name)

    flooding = asyncio.ensure_future(sender(flood, "flood", 1000))
    await turns()
    asking = asyncio.ensure_future(sender(other, "other", 1))  # arrives behind the flood
    for _ in range(4):
        queue.take()
        await turns()
    stop.set()
    queue.take()
    await turns()
    await asking
    flooding.cancel()
    await asyncio.gather(flooding, return_exceptions=True)
    # the flood's first command went in at once, its second was waiting before the other one
    # came; from then on the turns alternate
    assert order[:4] == ["flood", "flood", "other", "flood"]


async def test_a_lane_at_its_bound_keeps_its_turn_and_others_go_by() -> None:
    queue = Room(10)
    gate = UplinkGate(in_flight=1, room=queue.room, wait_room=queue.wait_room)
    busy, free = gate.lane(), gate.lane()
    assert gate.try_admit(busy)
    blocked = asyncio.ensure_future(gate.admit(busy))
    await turns()
    await asyncio.wait_for(gate.admit(free), 1)  # not behind the lane waiting for its answer
    assert not blocked.done()
    gate.done(busy)
    await asyncio.wait_for(blocked, 1)


async def test_closing_wakes_the_waiting_lanes_and_refuses_later_commands() -> None:
    gate = UplinkGate(in_flight=1)
    lane = gate.lane()
    assert gate.try_admit(lane)
    waiting = asyncio.ensure_future(gate.admit(lane))
    await turns()
    assert gate.close() == 1
    with pytest.raises(GateClosed):
        await waiting
    with pytest.raises(GateClosed):
        gate.try_admit(gate.lane())
    with pytest.raises(GateClosed):
        await gate.admit(gate.lane())


async def test_a_lane_cancelled_after_its_turn_gives_the_place_back() -> None:
    queue = Room(1)
    gate = UplinkGate(in_flight=5, room=queue.room, wait_room=queue.wait_room)
    first, second = gate.lane(), gate.lane()
    queue.queued = 1
    cancelled = asyncio.ensure_future(gate.admit(first))
    await turns()
    queue.take()
    for _ in range(10):  # the watcher wakes and admits `first`...
        if first.in_flight:
            break
        await asyncio.sleep(0)
    assert first.in_flight == 1 and not cancelled.done()
    cancelled.cancel()  # ... which is cancelled before it queues anything
    await asyncio.gather(cancelled, return_exceptions=True)
    assert first.in_flight == 0
    await asyncio.wait_for(gate.admit(second), 1)
    assert second.in_flight == 1


def test_the_bound_is_at_least_one() -> None:
    with pytest.raises(ValueError, match="at least 1"):
        UplinkGate(in_flight=0)
