"""Bulk enqueue: a batch of one port's messages queued in one operation (``put_many``,
``input_bulk_callable``) behaves exactly as the same messages put one by one."""

from __future__ import annotations

import asyncio
import struct
from typing import Any

import pytest

from fprimepy import ActiveComponent, async_input
from fprimepy.core.errors import QueueFullError
from fprimepy.core.queue import MessageQueue
from fprimepy.testing import ComponentHarness
from tests.core.parts import Number, Sink

PORTS = ("strict", "lossy", "blocking", "hooked_in", "urgent")


def _record(name: str) -> Any:
    def handler(value: int) -> tuple[str, int]:
        return name, value

    return handler


def test_put_many_pops_as_that_many_puts_with_priorities_and_fifo_among_equals() -> None:
    one, bulk = MessageQueue(100), MessageQueue(100)
    low, high = _record("low"), _record("high")
    for q in (one, bulk):
        q.put((low, (0,), "low"))
    for i in (1, 2, 3):
        one.put((low, (i,), "low"))
    bulk.put_many(low, [(1,), (2,), (3,)], "low")
    for q in (one, bulk):
        q.put((high, (9,), "high"), priority=5)
        q.put((low, (4,), "low"))
    assert len(one) == len(bulk) == 6
    assert one.high_water == bulk.high_water == 6
    taken = [[func(*args) for func, args, _ in (q.pop() for _ in range(6))] for q in (one, bulk)]
    assert taken[0] == taken[1] == [("high", 9), *(("low", i) for i in range(5))]
    assert len(bulk) == 0


def test_put_many_takes_an_iterator_that_knows_its_length_and_unpacks_when_taken() -> None:
    q = MessageQueue(10)
    record = struct.Struct(">I")
    q.put_many(_record("v"), record.iter_unpack(record.pack(7) + record.pack(8)), "v")
    assert len(q) == 2
    func, args, name = q.pop()
    assert (func(*args), name, len(q)) == (("v", 7), "v", 1)


def test_put_many_of_a_generator_counts_every_message() -> None:
    q = MessageQueue(10)
    q.put_many(_record("g"), ((i,) for i in range(3)), "g")
    assert len(q) == 3
    assert [q.pop()[1] for _ in range(3)] == [(0,), (1,), (2,)]


def _enqueue(port: str, already: int, bulk: bool) -> tuple[Any, ...]:
    """Put 8 messages on ``port`` of a queue of 5 already holding ``already``, one by one (each
    call caught, as the transport link does) or in bulk; what came of it, once dispatched."""
    h = ComponentHarness(Sink, name="sink", queue_size=5)
    for i in range(already):
        h.invoke("blocking", 0, 100 + i)  # block: may go over capacity
    errors: list[str] = []
    values = list(range(8))
    if bulk:
        put = h.component.input_bulk_callable(port)
        assert put is not None
        put([(v,) for v in values], lambda _args, exc: errors.append(f"{exc!r}"))
    else:
        for value in values:
            try:
                h.invoke(port, 0, value)
            except Exception as exc:
                errors.append(f"{exc!r}")
    queued = h.component.statistics()
    h.dispatch_all()
    return (
        errors,
        queued,
        h.component.got,
        h.component.hooked,
        h.tlm("MsgsDropped"),
        h.component.statistics(),
    )


@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("already", [0, 2, 5, 6])
def test_a_bulk_put_honours_depth_and_queue_full_policy_exactly_like_single_puts(
    port: str, already: int
) -> None:
    assert _enqueue(port, already, bulk=True) == _enqueue(port, already, bulk=False)


def test_without_on_error_a_bulk_put_raises_where_single_puts_would_and_queues_no_more() -> None:
    h = ComponentHarness(Sink, name="sink", queue_size=3)
    bulk = h.component.input_bulk_callable("strict")
    assert bulk is not None
    with pytest.raises(QueueFullError, match=r"queue of sink is full \(3 messages\)"):
        bulk([(v,) for v in range(5)])
    assert h.queue_depth == 3
    h.dispatch_all()
    assert h.component.got == [("strict", 0), ("strict", 1), ("strict", 2)]


def test_sync_and_guarded_inputs_have_no_bulk_callable_and_indexes_are_checked() -> None:
    from tests.core.parts import Doubler

    assert Doubler("d").input_bulk_callable("double") is None
    with pytest.raises(IndexError):
        Sink("s").input_bulk_callable("many", 3)


class Chain(ActiveComponent):
    """Records what it handles; the first message asks for an urgent one of its own."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.got: list[tuple[str, int]] = []
        self.depths: list[int] = []

    @async_input(Number)
    def normal(self, index: int, value: int) -> None:
        self.got.append(("normal", value))
        self.depths.append(len(self._queue or ()))
        if value == 0:
            self.input_callable("urgent")(99)
        if value == 2:
            raise RuntimeError("bad value 2")

    @async_input(Number, priority=10)
    def urgent(self, index: int, value: int) -> None:
        self.got.append(("urgent", value))

    @async_input(Number)
    async def slow(self, index: int, value: int) -> None:
        await asyncio.sleep(0)
        self.got.append(("slow", value))


async def test_an_active_component_handles_a_run_in_order_with_priority_and_faults() -> None:
    chain = Chain("chain", queue_size=10)
    faults: list[Any] = []
    chain._fault = lambda handler, exc: faults.append((handler, str(exc)))  # type: ignore[method-assign]
    bulk = chain.input_bulk_callable("normal")
    slow = chain.input_bulk_callable("slow")
    assert bulk is not None and slow is not None
    bulk([(v,) for v in range(4)])
    slow([(10,), (11,)])
    started = asyncio.get_running_loop().create_future()
    task = asyncio.create_task(chain._run_lifecycle(started))
    await started
    for _ in range(20):
        await asyncio.sleep(0)
    # the urgent message, queued while the run was being handled, came next; the fault in
    # normal(2) became a fault and the run went on; each handler saw the depth of the moment
    assert chain.got == [
        ("normal", 0),
        ("urgent", 99),
        ("normal", 1),
        ("normal", 2),
        ("normal", 3),
        ("slow", 10),
        ("slow", 11),
    ]
    assert chain.depths == [5, 4, 3, 2]
    assert faults == [("normal", "bad value 2")]
    assert len(chain._queue or ()) == 0
    stats = chain.statistics()
    assert stats is not None and stats.high_water == 6
    chain._request_stop()
    await task
