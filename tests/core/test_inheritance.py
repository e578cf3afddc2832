"""Declarations are inherited: a subclass keeps every command, event, channel, parameter and port of
its bases, with the same ids; an override keeps the id of what it overrides unless it gives one."""

from __future__ import annotations

import pytest

from fprimepy import (
    F32,
    U32,
    ActiveComponent,
    DefinitionError,
    PassiveComponent,
    Port,
    Severity,
    async_input,
    command,
    event,
    parameter,
    sync_input,
    telemetry,
)
from fprimepy.testing import ComponentHarness


class Count(Port):
    n: U32


class Base(PassiveComponent):
    Total = telemetry(U32)
    GAIN = parameter(F32, default=1.0)

    @sync_input(Count)
    def countIn(self, index: int, n: int) -> None:
        self.Pinged(n)

    @command()
    def PING(self, n: U32) -> None:
        self.Pinged(n)

    @event(Severity.ACTIVITY_HI, "ping {}")
    def Pinged(self, n: U32) -> None: ...

    @event(Severity.ACTIVITY_LO, "late", id=7)
    def Late(self) -> None: ...


class Child(Base):
    Extra = telemetry(U32)

    def countIn(self, index: int, n: int) -> None:
        self.Pinged(n * 10)

    def PING(self, n: int) -> None:
        self.Pinged(n + 1)

    @event(Severity.ACTIVITY_LO, "other")
    def Other(self) -> None: ...


def _ids(cls: type[PassiveComponent]) -> dict[str, dict[str, int | None]]:
    m = cls.__fprimepy_model__
    return {
        "events": {k: v.id for k, v in m.events.items()},
        "commands": {k: v.opcode for k, v in m.commands.items()},
        "channels": {k: v.id for k, v in m.channels.items()},
        "params": {k: v.id for k, v in m.params.items()},
    }


def test_subclass_keeps_every_inherited_declaration_with_its_id() -> None:
    base, child = _ids(Base), _ids(Child)
    for kind in ("commands", "channels", "params"):
        assert {k: child[kind][k] for k in base[kind]} == base[kind]
    assert child["events"]["Pinged"] == base["events"]["Pinged"] == 0
    assert child["events"]["Late"] == base["events"]["Late"] == 7
    assert child["channels"]["Extra"] == 1


def test_new_events_of_a_subclass_follow_the_inherited_ones_and_the_fault_event_comes_last() -> (
    None
):
    events = _ids(Child)["events"]
    assert events == {"Pinged": 0, "Late": 7, "Other": 8, "HandlerFault": 9}
    assert _ids(Base)["events"]["HandlerFault"] == 8


def test_inherited_event_emits_with_the_subclass_numbering() -> None:
    h = ComponentHarness(Child, base_id=0x400)
    h.component.Other()
    h.component.Pinged(3)
    assert [(r.name, r.id) for r in h.events.all] == [("Other", 0x408), ("Pinged", 0x400)]


def test_plain_method_overrides_a_command_handler_and_keeps_its_opcode() -> None:
    h = ComponentHarness(Child)
    h.send_cmd("PING", 4)
    assert h.event_args("Pinged") == [(5,)]
    child, base = Child.__fprimepy_model__.commands, Base.__fprimepy_model__.commands
    assert child["PING"].opcode == base["PING"].opcode
    assert child["PING"].handler is Child.PING


def test_plain_method_overrides_an_input_port_handler() -> None:
    h = ComponentHarness(Child)
    h.invoke("countIn", 0, 2)
    assert h.event_args("Pinged") == [(20,)]


def test_redeclared_event_keeps_the_id_of_what_it_overrides() -> None:
    class Louder(Base):
        @event(Severity.WARNING_HI, "PING {}")
        def Pinged(self, n: U32) -> None: ...

        @event(Severity.ACTIVITY_HI, "later")
        def Late(self) -> None: ...

    events = Louder.__fprimepy_model__.events
    assert (events["Pinged"].id, events["Late"].id) == (0, 7)
    assert events["Pinged"].severity is Severity.WARNING_HI


def test_override_with_an_explicit_id_takes_it() -> None:
    class Moved(Base):
        @event(Severity.ACTIVITY_HI, "ping {}", id=0x20)
        def Pinged(self, n: U32) -> None: ...

    assert Moved.__fprimepy_model__.events["Pinged"].id == 0x20


def test_hiding_an_inherited_event_with_a_plain_method_names_both_classes() -> None:
    with pytest.raises(
        DefinitionError, match=r"Hider: Pinged .* overrides the event Pinged of Base"
    ):

        class Hider(Base):
            def Pinged(self, n: int) -> None:
                pass


def test_hiding_an_inherited_channel_is_an_error() -> None:
    with pytest.raises(DefinitionError, match="overrides the channel Total of Base"):

        class Hider(Base):
            Total = 3  # type: ignore[assignment]


def test_command_override_with_other_arguments_is_an_error() -> None:
    with pytest.raises(DefinitionError, match="overrides command PING with other arguments"):

        class Wrong(Base):
            def PING(self, m: int) -> None:
                pass


def test_active_subclass_of_an_abstract_active_base_inherits_async_ports() -> None:
    class Worker(ActiveComponent):
        __fprimepy_abstract__ = True

        @async_input(Count)
        def work(self, index: int, n: int) -> None:
            self.Done(n)

        @event(Severity.ACTIVITY_HI, "done {}")
        def Done(self, n: U32) -> None: ...

    class Mine(Worker):
        pass

    h = ComponentHarness(Mine)
    h.invoke("work", 0, 9)
    h.dispatch_all()
    assert h.event_args("Done") == [(9,)]
    assert "work" in Mine.__fprimepy_model__.inputs
