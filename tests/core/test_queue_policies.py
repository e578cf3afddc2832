"""Async ports: priority order and the four queue-full policies, exactly as F Prime."""

from __future__ import annotations

import asyncio

import pytest

from fprimepy.core.errors import QueueFullError
from fprimepy.testing import ComponentHarness
from tests.core.parts import Box, Sink, Source


def test_highest_priority_first_and_fifo_among_equals() -> None:
    h = ComponentHarness(Sink, queue_size=10)
    h.invoke("strict", 0, 1)
    h.invoke("urgent", 0, 2)
    h.invoke("strict", 0, 3)
    h.invoke("urgent", 0, 4)
    h.dispatch_all()
    assert h.component.got == [("urgent", 2), ("urgent", 4), ("strict", 1), ("strict", 3)]


def test_assert_policy_raises_queue_full_naming_the_instance_and_port() -> None:
    h = ComponentHarness(Sink, name="sink", queue_size=2)
    h.invoke("strict", 0, 1)
    h.invoke("strict", 0, 2)
    with pytest.raises(
        QueueFullError, match=r"queue of sink is full \(2 messages\): assert on sink\.strict"
    ):
        h.invoke("strict", 0, 3)


def test_drop_policy_discards_and_counts_in_telemetry() -> None:
    h = ComponentHarness(Sink, queue_size=2)
    for i in range(5):
        h.invoke("lossy", 0, i)
    h.dispatch_all()
    assert h.component.got == [("lossy", 0), ("lossy", 1)]
    assert h.tlm("MsgsDropped") == [1, 2, 3]
    stats = h.component.statistics()
    assert stats is not None and stats.dropped == 3 and stats.high_water == 2


def test_hook_policy_calls_the_overflow_hook_with_the_arguments() -> None:
    h = ComponentHarness(Sink, queue_size=1)
    h.invoke("hooked_in", 0, 1)
    h.invoke("hooked_in", 0, 2)
    h.dispatch_all()
    assert h.component.got == [("hooked", 1)]
    assert h.component.hooked == [2]


async def test_block_policy_makes_the_sending_component_wait_and_loses_nothing() -> None:
    source, sink = Source("src", queue_size=4), Sink("sink", queue_size=2)
    source.connect_output("out", 0, sink.input_callable("blocking"))
    loop = asyncio.get_running_loop()
    src_started, sink_started = loop.create_future(), loop.create_future()
    src_task = asyncio.create_task(source._run_lifecycle(src_started))
    await src_started
    source.input_callable("go")(5)  # the source sends 0..4 into a queue of 2
    for _ in range(20):
        await asyncio.sleep(0)
    # the sink is not running yet: its queue holds more than its capacity, the source waits
    assert len(sink._queue or ()) == 5
    assert source._blocked_on
    sink_task = asyncio.create_task(sink._run_lifecycle(sink_started))
    await sink_started
    for _ in range(50):
        await asyncio.sleep(0)
    assert sink.got == [("blocking", i) for i in range(5)]
    assert not source._blocked_on
    for c in (source, sink):
        c._request_stop()
    await asyncio.gather(src_task, sink_task)


def test_queued_component_runs_messages_only_when_dispatched() -> None:
    box = Box("box")
    box.input_callable("put")(1)
    box.input_callable("put")(2)
    assert box.got == []
    box.input_callable("tick")(0)
    assert box.got == [1, 2]


def test_a_raising_async_handler_becomes_a_warning_event_and_the_queue_goes_on() -> None:
    h = ComponentHarness(Sink, name="sink")
    h.invoke("explode", 0, 7)
    h.invoke("strict", 0, 8)
    h.dispatch_all()
    (fault,) = h.events["HandlerFault"]
    assert fault.severity.name == "WARNING_HI"
    assert fault.text == "sink.explode raised RuntimeError: bad value 7"
    assert h.component.got == [("strict", 8)]


def test_fatal_fault_policy_lets_the_exception_out() -> None:
    h = ComponentHarness(Sink, fault_policy="fatal")
    h.invoke("explode", 0, 1)
    with pytest.raises(RuntimeError, match="bad value 1"):
        h.dispatch_all()
