"""The command dispatcher: registration, routing by opcode, completion events, invalid opcodes."""

from __future__ import annotations

import asyncio

from fprimepy import CmdResponse
from fprimepy.components.svc import CommandDispatcher
from fprimepy.testing import ComponentHarness


def make() -> ComponentHarness[CommandDispatcher]:
    return ComponentHarness(CommandDispatcher, name="cmdDisp", base_id=0x100)


def test_registration_builds_the_opcode_table_with_events() -> None:
    h = make()
    h.invoke("compCmdReg", 3, 0x500)
    h.invoke("compCmdReg", 4, 0x500)
    assert h.component.table == {0x500: 4}
    assert h.events.names() == ["OpCodeRegistered", "OpCodeReregistered", "OpCodeRegistered"]
    assert h.events["OpCodeRegistered"][0].text == "Opcode 500 registered to port 3 slot 0"


def test_routed_command_is_dispatched_then_completed_and_answered_to_its_source() -> None:
    h = make()
    h.invoke("compCmdReg", 2, 0x777)
    h.clear()
    h.invoke("seqCmdBuff", 1, 0x777, 42, [1, 2])
    h.dispatch_all()
    (sent,) = h.from_port["compCmdSend"]
    assert sent.index == 2
    opcode, seq, args = sent.args
    assert (opcode, args) == (0x777, [1, 2])
    h.invoke("compCmdStat", 0, 0x777, seq, CmdResponse.OK)
    h.dispatch_all()
    assert h.events.names() == ["OpCodeDispatched", "OpCodeCompleted"]
    (status,) = h.from_port["seqCmdStatus"]
    assert (status.index, status.args) == (1, (0x777, 42, CmdResponse.OK))
    assert h.tlm("CommandsDispatched") == [1]


def test_error_response_gives_opcode_error_and_counts() -> None:
    h = make()
    h.invoke("compCmdReg", 0, 0x10)
    h.invoke("seqCmdBuff", 0, 0x10, 1, [])
    h.dispatch_all()
    seq = h.from_port["compCmdSend"][0].args[1]
    h.invoke("compCmdStat", 0, 0x10, seq, CmdResponse.EXECUTION_ERROR)
    h.dispatch_all()
    assert h.events["OpCodeError"][0].text == "Opcode 10 completed with error EXECUTION_ERROR"
    assert h.tlm("CommandErrors") == [1]


async def test_unknown_opcode_is_an_invalid_command_event_and_response() -> None:
    h = make()
    async with h.running():
        future = h.component.submit(0x999)
        h.dispatch_all()
        assert await asyncio.wait_for(future, 1) is CmdResponse.INVALID_OPCODE
    assert h.events["InvalidCommand"][0].text == "Invalid opcode 999 received"


def test_no_op_command_emits_its_event() -> None:
    h = make()
    h.send_cmd("CMD_NO_OP")
    h.send_cmd("CMD_NO_OP_STRING", "hello")
    h.assert_cmd_response(0, "CMD_NO_OP", CmdResponse.OK)
    assert [e.text for e in h.events if e.name.startswith("NoOp")] == [
        "Received a NO-OP command",
        "Received a NO-OP string=hello",
    ]


async def test_a_command_whose_routing_call_fails_answers_execution_error_at_once() -> None:
    """A component on a node that is away: the call raises (PeerUnavailableError)."""
    h = make()
    h.invoke("compCmdReg", 2, 0x777)

    def away(index: int, opcode: int, seq: int, args: object) -> None:
        raise ConnectionError("simManager.cmdIn[0] is on node b, which is not reachable")

    h.on_from("compCmdSend", away)
    async with h.running():
        future = h.component.submit(0x777)
        h.dispatch_all()
        assert await asyncio.wait_for(future, 1) is CmdResponse.EXECUTION_ERROR
    assert h.component.pending_commands == 0
    assert h.events["OpCodeError"][0].text == "Opcode 777 completed with error EXECUTION_ERROR"
    assert "not reachable" in h.events["HandlerFault"][0].text
    assert h.tlm("CommandErrors") == [1]


def test_a_sequencer_command_whose_routing_call_fails_is_answered_to_its_source() -> None:
    h = make()
    h.invoke("compCmdReg", 0, 0x10)

    def away(index: int, opcode: int, seq: int, args: object) -> None:
        raise ConnectionError("away")

    h.on_from("compCmdSend", away)
    h.invoke("seqCmdBuff", 1, 0x10, 42, [])
    h.dispatch_all()
    (status,) = h.from_port["seqCmdStatus"]
    assert (status.index, status.args) == (1, (0x10, 42, CmdResponse.EXECUTION_ERROR))
    assert h.component.pending_commands == 0


async def test_sources_outside_the_components_get_half_the_queue() -> None:
    """The other half stays for the responses of the commands in progress."""
    h = ComponentHarness(CommandDispatcher, name="cmdDisp", base_id=0x100, queue_size=8)
    dispatcher = h.component
    assert dispatcher.room() == 4
    futures = [dispatcher.submit(0x999) for _ in range(4)]
    assert dispatcher.room() == 0
    waiting = asyncio.ensure_future(dispatcher.wait_room())
    await asyncio.sleep(0)
    assert not waiting.done()
    h.dispatch_all()  # the dispatcher takes them (INVALID_OPCODE)
    await asyncio.wait_for(waiting, 1)
    assert dispatcher.room() == 4
    assert [f.result() for f in futures] == [CmdResponse.INVALID_OPCODE] * 4
