"""The F Prime kind rules are checked when a component class is defined."""

from __future__ import annotations

import pytest

from fprimepy import (
    U32,
    ActiveComponent,
    DefinitionError,
    PassiveComponent,
    Port,
    QueuedComponent,
    Sched,
    Severity,
    async_input,
    command,
    event,
    output,
    parameter,
    sync_input,
    telemetry,
)


class Compute(Port, returns=int):
    x: int


def test_passive_component_with_async_input_is_an_error_naming_class_and_port() -> None:
    with pytest.raises(
        DefinitionError, match=r"passive component Bad may not have async input port 'tick'"
    ):

        class Bad(PassiveComponent):
            @async_input(Sched)
            def tick(self, index: int, context: int) -> None: ...


def test_passive_component_with_async_command_is_an_error() -> None:
    with pytest.raises(
        DefinitionError, match=r"passive component Bad may not have async command 'GO'"
    ):

        class Bad(PassiveComponent):
            @command(kind="async")
            def GO(self) -> None: ...


def test_active_component_without_async_input_is_an_error() -> None:
    with pytest.raises(
        DefinitionError,
        match=r"active component Idle must have an async input port or async command",
    ):

        class Idle(ActiveComponent):
            @sync_input(Sched)
            def tick(self, index: int, context: int) -> None: ...


def test_queued_component_without_async_input_is_an_error() -> None:
    with pytest.raises(DefinitionError, match=r"queued component Q must have an async input"):

        class Q(QueuedComponent):
            pass


def test_async_input_with_return_type_is_an_error() -> None:
    with pytest.raises(
        DefinitionError, match=r"async input port 'compute' has a port type with a return value"
    ):

        class Bad(ActiveComponent):
            @async_input(Compute)
            def compute(self, index: int, x: int) -> int:
                return x


def test_hook_policy_needs_an_overflow_hook_method() -> None:
    with pytest.raises(
        DefinitionError, match=r"queue_full='hook' but no method tick_overflow_hook"
    ):

        class Bad(ActiveComponent):
            @async_input(Sched, queue_full="hook")
            def tick(self, index: int, context: int) -> None: ...


def test_duplicate_opcode_is_an_error() -> None:
    with pytest.raises(
        DefinitionError, match=r"opcode 0x1 of command B is already used by command A"
    ):

        class Bad(PassiveComponent):
            @command(opcode=1)
            def A(self) -> None: ...

            @command(opcode=1)
            def B(self) -> None: ...


def test_event_format_must_have_one_field_per_argument() -> None:
    with pytest.raises(
        DefinitionError, match=r"event Said has 2 argument\(s\) but its format 'said {}' has 1"
    ):

        class Bad(PassiveComponent):
            @event(Severity.ACTIVITY_LO, "said {}")
            def Said(self, a: U32, b: U32) -> None: ...


def test_sync_input_may_not_be_async_def() -> None:
    with pytest.raises(
        DefinitionError, match=r"sync input port 'tick' may not have an async def handler"
    ):

        class Bad(PassiveComponent):
            @sync_input(Sched)
            async def tick(self, index: int, context: int) -> None: ...


def test_ids_are_numbered_like_fpp_with_parameter_commands_in_sequence() -> None:
    class Numbered(PassiveComponent):
        @command()
        def FIRST(self) -> None: ...

        GAIN = parameter(U32, default=1)

        @command(opcode=0x10)
        def LATER(self) -> None: ...

        @command()
        def NEXT(self) -> None: ...

        A = telemetry(U32)
        B = telemetry(U32, id=5)
        C = telemetry(U32)

    m = Numbered.__fprimepy_model__
    assert {n: c.opcode for n, c in m.commands.items()} == {
        "FIRST": 0,
        "GAIN_PRM_SET": 1,
        "GAIN_PRM_SAVE": 2,
        "LATER": 0x10,
        "NEXT": 0x11,
    }
    assert [m.channels[c].id for c in ("A", "B", "C")] == [0, 5, 6]


def test_special_ports_are_implied_by_what_the_component_declares() -> None:
    class Plain(PassiveComponent):
        out = output(Sched)

    class Rich(PassiveComponent):
        X = telemetry(U32)
        P = parameter(U32, default=0)

    assert set(Plain.__fprimepy_model__.outputs) == {"out", "logOut", "timeGetOut"}
    assert set(Plain.__fprimepy_model__.inputs) == set()
    rich = Rich.__fprimepy_model__
    assert {"cmdRegOut", "cmdResponseOut", "tlmOut", "prmGetOut", "prmSetOut"} <= set(rich.outputs)
    assert "cmdIn" in rich.inputs
    assert rich.kind == "passive"
