"""Values out of their range on the command path (issue #14, item 6).

F32 parameters: F Prime takes any IEEE bit pattern, NaN included; fprimepy refuses NaN, the
infinities and values past the F32 range where they come in (``_PRM_SET`` answers
VALIDATION_ERROR, a stored one loads as the default). A bool argument is one byte, 0xFF or 0x00:
any other byte is a FORMAT_ERROR before the handler runs.
"""

from __future__ import annotations

import struct
from typing import Any

import pytest

from fprimepy import CmdResponse, ParamValid, PassiveComponent, command
from fprimepy.testing import ComponentHarness
from tests.core.parts import Thermostat


@pytest.mark.parametrize(
    "value", [float("nan"), float("inf"), float("-inf"), 3.5e38, -1e300, 10**400]
)
def test_prm_set_refuses_a_value_that_is_no_f32_number(value: float) -> None:
    h = ComponentHarness(Thermostat)
    h.send_cmd("SETPOINT_PRM_SET", 22.0)
    h.send_cmd("SETPOINT_PRM_SET", value)
    assert [r.response for r in h.cmd_responses] == [CmdResponse.OK, CmdResponse.VALIDATION_ERROR]
    assert h.component.SETPOINT.value == 22.0
    assert h.component.updated == ["SETPOINT"]


@pytest.mark.parametrize("bits", [float("nan"), float("inf"), float("-inf")])
def test_prm_set_refuses_serialized_nan_and_infinities(bits: float) -> None:
    h = ComponentHarness(Thermostat)
    h.send_raw_cmd(h.opcode("SETPOINT_PRM_SET"), struct.pack(">f", bits))
    h.send_raw_cmd(h.opcode("SETPOINT_PRM_SET"), struct.pack(">f", 3.4e38))  # the largest: fine
    assert [r.response for r in h.cmd_responses] == [CmdResponse.VALIDATION_ERROR, CmdResponse.OK]


def test_a_stored_nan_loads_as_the_default() -> None:
    h = ComponentHarness(Thermostat)
    h.param_set("SETPOINT", float("nan"))
    h.load_parameters()
    assert h.component.SETPOINT.value == 20.0
    assert h.component.SETPOINT.valid is ParamValid.DEFAULT


class Switch(PassiveComponent):
    """A command with a bool argument."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.states: list[bool] = []

    @command()
    def SET(self, on: bool) -> None:
        self.states.append(on)


@pytest.mark.parametrize("byte", [b"\x07", b"\x01", b"\xfe"])
def test_a_bool_byte_other_than_ff_and_00_is_a_format_error(byte: bytes) -> None:
    h = ComponentHarness(Switch)
    opcode = h.opcode("SET")
    for args in (b"\xff", byte, b"\x00"):
        h.send_raw_cmd(opcode, args)
    assert [r.response.name for r in h.cmd_responses] == ["OK", "FORMAT_ERROR", "OK"]
    assert h.component.states == [True, False]
