"""Commands: every response code, argument validation, kinds, and opcodes relative to the base id."""

from __future__ import annotations

import struct

from fprimepy import CmdResponse
from fprimepy.testing import ComponentHarness
from tests.core.parts import Thermostat


def make() -> ComponentHarness[Thermostat]:
    return ComponentHarness(Thermostat, name="thermo", base_id=0x400)


def test_commands_register_their_absolute_opcodes_at_start() -> None:
    h = make()
    assert h.registered == sorted(h.registered)
    assert h.opcode("SETPOINT_PRM_SET") == 0x400
    assert h.opcode("SET_MODE") == 0x402
    assert h.registered[0] == 0x400 and len(h.registered) == 8


def test_sync_command_responds_ok_at_once() -> None:
    h = make()
    h.send_cmd("SET_MODE", 2)
    h.assert_cmd_response(0, "SET_MODE", CmdResponse.OK, seq=0)
    assert h.tlm("Mode") == [2]


def test_command_error_gives_its_response_code() -> None:
    h = make()
    h.send_cmd("SET_MODE", 9)
    h.assert_cmd_response(0, "SET_MODE", CmdResponse.VALIDATION_ERROR)


def test_wrong_typed_argument_is_a_validation_error() -> None:
    h = make()
    h.send_cmd("SET_MODE", "warm")
    h.send_cmd("SET_MODE", -1)
    assert [r.response for r in h.cmd_responses] == [CmdResponse.VALIDATION_ERROR] * 2


def test_missing_or_extra_arguments_are_a_format_error() -> None:
    h = make()
    h.send_cmd("SET_MODE")
    h.send_cmd("SET_MODE", 1, 2)
    h.send_cmd("SET_MODE", bogus=1)
    assert [r.response for r in h.cmd_responses] == [CmdResponse.FORMAT_ERROR] * 3


def test_serialized_arguments_are_decoded_and_short_buffers_are_a_format_error() -> None:
    h = make()
    h.send_raw_cmd(h.opcode("SET_MODE"), struct.pack(">I", 3))
    h.send_raw_cmd(h.opcode("SET_MODE"), b"\x00\x01")
    assert [r.response for r in h.cmd_responses] == [CmdResponse.OK, CmdResponse.FORMAT_ERROR]


def test_unknown_opcode_is_invalid_opcode() -> None:
    h = make()
    h.send_raw_cmd(0x999, [])
    assert h.cmd_responses[0].response is CmdResponse.INVALID_OPCODE


def test_async_command_is_queued_and_answered_when_dispatched() -> None:
    h = make()
    h.send_cmd("HEAT", 1.5)
    assert h.cmd_responses == []
    h.dispatch_all()
    h.assert_cmd_response(0, "HEAT", CmdResponse.OK)
    assert h.events["Heating"][0].text == "Heating for 1.5 s"


def test_handler_may_answer_busy_and_a_crash_is_execution_error_plus_fault_event() -> None:
    h = make()
    h.send_cmd("BUSY_NOW")
    h.send_cmd("CRASH")
    h.dispatch_all()
    assert [r.response for r in h.cmd_responses] == [CmdResponse.BUSY, CmdResponse.EXECUTION_ERROR]
    assert h.events["HandlerFault"][0].args == (
        "thermo.CRASH",
        "ZeroDivisionError: division by zero",
    )


def test_guarded_command_runs_under_the_guard() -> None:
    h = make()
    h.send_cmd("REPORT", value=21.5)
    h.assert_cmd_response(0, "REPORT", CmdResponse.OK)
    assert h.tlm("Temperature") == [21.5]


async def test_async_def_command_answers_when_it_finishes_on_the_virtual_clock() -> None:
    h = make()
    async with h.running():
        h.send_cmd("SLOW", 2.0)
        h.dispatch_all()
        await h.advance(1.0)
        assert h.cmd_responses == []
        await h.advance(1.0)
    h.assert_cmd_response(0, "SLOW", CmdResponse.OK)
