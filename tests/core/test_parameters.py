"""Parameters: defaults, load at start, PRM_SET and PRM_SAVE commands."""

from __future__ import annotations

import struct

from fprimepy import CmdResponse, ParamValid
from fprimepy.testing import ComponentHarness
from tests.core.parts import Thermostat


def test_parameter_without_stored_value_uses_the_default() -> None:
    h = ComponentHarness(Thermostat)
    h.load_parameters()
    assert h.component.SETPOINT.value == 20.0
    assert h.component.SETPOINT.valid is ParamValid.DEFAULT


def test_parameter_loads_a_valid_stored_value() -> None:
    h = ComponentHarness(Thermostat)
    h.param_set("SETPOINT", 18.5)
    h.load_parameters()
    assert h.component.SETPOINT.value == 18.5
    assert h.component.SETPOINT.valid is ParamValid.VALID
    assert h.component.loaded == 1


def test_invalid_stored_value_falls_back_to_default() -> None:
    h = ComponentHarness(Thermostat)
    h.param_set("SETPOINT", 18.5, valid=ParamValid.INVALID)
    h.load_parameters()
    assert h.component.SETPOINT.value == 20.0


def test_prm_set_command_validates_sets_and_notifies() -> None:
    h = ComponentHarness(Thermostat)
    h.send_cmd("SETPOINT_PRM_SET", 22.0)
    h.send_cmd("SETPOINT_PRM_SET", "hot")
    assert [r.response for r in h.cmd_responses] == [CmdResponse.OK, CmdResponse.VALIDATION_ERROR]
    assert h.component.SETPOINT.value == 22.0
    assert h.component.updated == ["SETPOINT"]


def test_prm_save_sends_the_serialized_value_out_of_prm_set_out() -> None:
    h = ComponentHarness(Thermostat, base_id=0x10)
    h.send_cmd("SETPOINT_PRM_SET", 22.0)
    h.send_cmd("SETPOINT_PRM_SAVE")
    assert h.cmd_responses[-1].response is CmdResponse.OK
    assert h.saved_params == {0x10: struct.pack(">f", 22.0)}
