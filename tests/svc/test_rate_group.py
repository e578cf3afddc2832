"""Rate groups: members called in order with their contexts; a late cycle slips (hook policy)."""

from __future__ import annotations

from fprimepy.components.svc import RateGroup
from fprimepy.testing import ComponentHarness


def test_cycle_calls_members_in_order_with_their_contexts() -> None:
    h = ComponentHarness(RateGroup, init={"contexts": [7, 8]}, queue_size=2)
    order: list[tuple[int, int]] = []
    h.on_from("RateGroupMemberOut", lambda index, context: order.append((index, context)))
    h.invoke("CycleIn", 0, 1)
    h.dispatch_all()
    assert order[:2] == [(0, 7), (1, 8)]
    assert h.tlm("RgCycles") == [1]


def test_cycles_arriving_at_a_full_queue_slip_and_are_reported_throttled() -> None:
    h = ComponentHarness(RateGroup, queue_size=1)
    for tick in range(8):
        h.invoke("CycleIn", 0, tick)
    assert h.tlm("RgCycleSlips") == [1, 2, 3, 4, 5, 6, 7]
    assert len(h.events["CycleSlip"]) == 5
