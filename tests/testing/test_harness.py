"""The one-component harness itself: recorders, handlers on output ports, pumping, timers, fixtures."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest

from fprimepy import CmdResponse
from fprimepy.components.demo import Counter, Recorder, SignalGen, SignalType
from fprimepy.components.svc import RateGroupDriver
from fprimepy.testing import ComponentHarness


def test_every_output_port_is_recorded_with_its_index_and_time() -> None:
    h = ComponentHarness(SignalGen, init={"sample_rate": 4.0})
    h.invoke("schedIn", 0, 0)
    h.invoke("schedIn", 0, 1)
    assert h.queue_depth == 2
    assert h.dispatch_one() is True
    h.dispatch_all()
    values = [call.args[0] for call in h.from_port["valueOut"]]
    assert values[0] == 0.0 and values[1] == pytest.approx(0.7071, abs=1e-3)
    assert h.tlm("Output") == values


def test_on_from_supplies_return_values_and_side_effects() -> None:
    h = ComponentHarness(RateGroupDriver, init={"period": 1.0, "dividers": [1, 2]})
    seen: list[tuple[int, int]] = []
    h.on_from("cycleOut", lambda index, context: seen.append((index, context)))
    for _ in range(4):
        h.component.tick()
    assert seen == [(0, 1), (0, 2), (1, 2), (0, 3), (0, 4), (1, 4)]


async def test_timers_run_on_the_virtual_clock_inside_running() -> None:
    h = ComponentHarness(RateGroupDriver, init={"period": 0.5, "dividers": [1]})
    async with h.running():
        await h.advance(2.0)
    assert [c.args for c in h.from_port["cycleOut"]] == [(1,), (2,), (3,), (4,)]
    assert [c.time for c in h.from_port["cycleOut"]] == [0.5, 1.0, 1.5, 2.0]


def test_queued_component_dispatches_when_its_sync_port_says_so() -> None:
    h = ComponentHarness(Recorder)
    h.invoke("valueIn", 0, 0.5)
    h.invoke("valueIn", 0, -2.0)
    assert h.tlm("Samples") == []
    h.invoke("schedIn", 0, 0)
    assert h.tlm("Samples") == [2]
    assert h.tlm("Peak") == [0.5, 2.0]


def test_clear_forgets_every_history() -> None:
    h = ComponentHarness(Counter)
    h.send_cmd("Counter_Set", 5)
    assert h.events.size == 1 and len(h.cmd_responses) == 1
    h.clear()
    assert h.events.size == 0 and h.cmd_responses == [] and h.tlm("Count") == []


def test_assert_cmd_response_explains_a_mismatch() -> None:
    h = ComponentHarness(SignalGen)
    h.send_cmd("SignalGen_Settings", 1.0, 1.0, SignalType.SQUARE)
    h.dispatch_all()
    with pytest.raises(
        AssertionError,
        match=r"command response #0 is \('SignalGen_Settings', <CmdResponse.OK: 0>\)",
    ):
        h.assert_cmd_response(0, "SignalGen_Settings", CmdResponse.BUSY)


def test_make_harness_fixture_builds_a_component(
    make_harness: Callable[..., ComponentHarness[Any]],
) -> None:
    h = make_harness(Counter, name="c", base_id=0x40)
    h.invoke("schedIn", 0, 0)
    assert h.tlm("Count") == [1]
    assert h.component.name == "c"
