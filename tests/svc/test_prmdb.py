"""The parameter database's file: F Prime's format, atomic writes, damaged files."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import pytest

from fprimepy import CmdResponse, ParamValid
from fprimepy.components.svc.prmdb import (
    ParameterFileError,
    PrmDb,
    decode_parameters,
    encode_parameters,
    write_parameter_file,
)
from fprimepy.testing import ComponentHarness


def test_file_format_is_crc_then_delimited_records() -> None:
    data = encode_parameters({0x1001: b"\x00\x00\x00\x05"})
    records = bytes([0xA5]) + struct.pack(">II", 8, 0x1001) + b"\x00\x00\x00\x05"
    assert data == struct.pack(">I", zlib.crc32(records) ^ 0xFFFFFFFF) + records
    assert decode_parameters(data) == {0x1001: b"\x00\x00\x00\x05"}


@pytest.mark.parametrize(
    ("damage", "stage"),
    [
        (lambda d: d[:3], "file shorter than its CRC"),
        (lambda d: d[:4] + b"\x00" + d[5:], "CRC mismatch"),
    ],
)
def test_damaged_files_are_refused_with_the_stage(damage: object, stage: str) -> None:
    data = encode_parameters({1: b"ab", 2: b"cd"})
    with pytest.raises(ParameterFileError, match=stage):
        decode_parameters(damage(data))  # type: ignore[operator]


def test_bad_record_inside_a_valid_crc_is_refused() -> None:
    records = bytes([0x5A]) + struct.pack(">II", 6, 1) + b"ab"
    data = struct.pack(">I", zlib.crc32(records) ^ 0xFFFFFFFF) + records
    with pytest.raises(ParameterFileError, match=r"bad delimiter 0x5a \(record 1\)"):
        decode_parameters(data)


def test_atomic_write_leaves_no_temporary_file(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "params.dat"
    write_parameter_file(path, {7: b"x"})
    write_parameter_file(path, {7: b"y"})
    assert decode_parameters(path.read_bytes()) == {7: b"y"}
    assert [p.name for p in path.parent.iterdir()] == ["params.dat"]


def test_prmdb_stores_values_answers_gets_and_saves_on_command(tmp_path: Path) -> None:
    path = tmp_path / "p.dat"
    h = ComponentHarness(PrmDb, init={"path": str(path)})
    assert h.invoke("getPrm", 0, 5) == (ParamValid.INVALID, b"")
    h.invoke("setPrm", 0, 5, b"\x01")
    h.dispatch_all()
    assert h.invoke("getPrm", 3, 5) == (ParamValid.VALID, b"\x01")
    h.send_cmd("PRM_SAVE_FILE")
    h.dispatch_all()
    h.assert_cmd_response(0, "PRM_SAVE_FILE", CmdResponse.OK)
    assert decode_parameters(path.read_bytes()) == {5: b"\x01"}
    assert h.events.names() == ["PrmIdAdded", "PrmFileSaveComplete"]
    again = ComponentHarness(PrmDb, init={"path": str(path)})
    assert again.invoke("getPrm", 0, 5) == (ParamValid.VALID, b"\x01")
    assert again.events["PrmFileLoadComplete"][0].text == "Parameter file loaded: 1 records"


def test_prmdb_without_a_path_answers_execution_error_to_save() -> None:
    h = ComponentHarness(PrmDb)
    h.send_cmd("PRM_SAVE_FILE")
    h.dispatch_all()
    h.assert_cmd_response(0, "PRM_SAVE_FILE", CmdResponse.EXECUTION_ERROR)
