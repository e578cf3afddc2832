"""Port kinds: sync and guarded calls with return values, arrays, fan-in, unconnected outputs."""

from __future__ import annotations

import pytest

from fprimepy.core.component import Component
from fprimepy.core.errors import GuardReentryError, UnconnectedPortError
from tests.core.parts import Doubler, Sink, Source


def _drain(component: Component) -> None:
    q = component._queue
    while q is not None and len(q):
        func, args, _ = q.pop()
        func(*args)


def test_sync_port_returns_the_handlers_value_with_its_index() -> None:
    d = Doubler("d")
    assert d.input_callable("double", 0)(5) == 10
    assert d.input_callable("double", 1)(5) == 11


def test_guarded_port_runs_under_the_component_guard() -> None:
    d = Doubler("d")
    assert d.input_callable("guarded_double")(4) == 8
    assert d._guard_held is False


def test_reentrant_guarded_call_is_an_error_naming_the_instance_and_port() -> None:
    d = Doubler("d")
    d.connect_output("loop", 0, d.input_callable("reenter"))
    with pytest.raises(
        GuardReentryError, match=r"guarded d\.reenter entered while d's guard is held"
    ):
        d.input_callable("reenter")(1)
    assert d._guard_held is False


def test_unconnected_output_port_error_names_instance_port_and_index() -> None:
    s = Source("src")
    with pytest.raises(UnconnectedPortError, match=r"output port src\.out\[1\] is not connected"):
        s.out[1](3)
    assert not s.out.is_connected(0)


def test_output_port_array_indexes_reach_their_own_targets() -> None:
    source, sink = Source("src"), Sink("sink")
    source.connect_output("out", 0, sink.input_callable("many", 0))
    source.connect_output("out", 1, sink.input_callable("many", 2))
    source.out(7)
    source.out[1](8)
    _drain(sink)
    assert sink.got == [("many[0]", 7), ("many[2]", 8)]


def test_fan_in_many_outputs_reach_one_input() -> None:
    a, b, sink = Source("a"), Source("b"), Sink("sink")
    target = sink.input_callable("strict")
    a.connect_output("out", 0, target)
    b.connect_output("out", 0, target)
    a.out(1)
    b.out(2)
    _drain(sink)
    assert sink.got == [("strict", 1), ("strict", 2)]


def test_input_index_out_of_range_is_rejected() -> None:
    with pytest.raises(IndexError, match=r"d\.double has 2 port\(s\); index 2 is out of range"):
        Doubler("d").input_callable("double", 2)
