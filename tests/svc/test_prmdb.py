"""The parameter database's file: F Prime's format, atomic writes, damaged files."""

from __future__ import annotations

import asyncio
import contextlib
import os
import stat
import struct
import threading
import time
import zlib
from pathlib import Path
from typing import Any

import pytest

from fprimepy import CmdResponse, EventRecord, ParamValid, files
from fprimepy.components.svc import prmdb
from fprimepy.components.svc.prmdb import (
    ParameterFileError,
    PrmDb,
    decode_parameters,
    encode_parameters,
    write_parameter_file,
)
from fprimepy.testing import ComponentHarness
from tests.gds.gdskit import ref_deployment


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


async def test_prmdb_stores_values_answers_gets_and_saves_on_command(tmp_path: Path) -> None:
    path = tmp_path / "p.dat"
    h = ComponentHarness(PrmDb, init={"path": str(path)})
    assert h.invoke("getPrm", 0, 5) == (ParamValid.INVALID, b"")
    h.invoke("setPrm", 0, 5, b"\x01")
    h.dispatch_all()
    assert h.invoke("getPrm", 3, 5) == (ParamValid.VALID, b"\x01")
    async with h.running():
        h.send_cmd("PRM_SAVE_FILE")
        h.dispatch_all()
        await h.advance(0)  # the file is written off the event loop; time waits for it
    h.assert_cmd_response(0, "PRM_SAVE_FILE", CmdResponse.OK)
    assert decode_parameters(path.read_bytes()) == {5: b"\x01"}
    assert h.events.names() == ["PrmIdAdded", "PrmFileSaveComplete"]
    again = ComponentHarness(PrmDb, init={"path": str(path)})
    assert again.invoke("getPrm", 0, 5) == (ParamValid.VALID, b"\x01")
    assert again.events["PrmFileLoadComplete"][0].text == "Parameter file loaded: 1 records"


async def test_prmdb_without_a_path_answers_execution_error_to_save() -> None:
    h = ComponentHarness(PrmDb)
    async with h.running():
        h.send_cmd("PRM_SAVE_FILE")
        h.dispatch_all()
        await h.advance(0)
    h.assert_cmd_response(0, "PRM_SAVE_FILE", CmdResponse.EXECUTION_ERROR)


# ---------------------------------------------------------------- hostile paths (issue #14)
def _feed_if_opened(fifo: Path, seconds: float = 5.0) -> None:
    """Write junk into ``fifo`` once someone opens it to read, so that a blocking reader ends
    (instead of hanging the test); gives up after ``seconds``."""

    def feed() -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError:  # no reader
                time.sleep(0.02)
                continue
            with contextlib.suppress(OSError):
                os.write(fd, b"junk")
            os.close(fd)
            return

    threading.Thread(target=feed, daemon=True).start()


@pytest.mark.parametrize(
    ("special", "kind"), [("fifo", "a FIFO"), ("/dev/zero", "a character device")]
)
async def test_a_path_that_is_not_a_regular_file_is_refused_and_the_deployment_starts(
    tmp_path: Path, special: str, kind: str
) -> None:
    path = Path(special)
    if special == "fifo":
        path = tmp_path / "params.fifo"
        os.mkfifo(path)
        _feed_if_opened(path)
    dep = ref_deployment(tmp_path, prmDb={"path": str(path), "save_on_shutdown": False})
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        assert await asyncio.wait_for(dep.command("cmdDisp.CMD_NO_OP"), 5) is CmdResponse.OK
    (error,) = [e for e in seen if e.name == "PrmFileReadError"]
    assert error.text == (
        f"Parameter file {path} unreadable: not a regular file ({kind}) at record 0; using defaults"
    )


def test_a_file_over_the_size_limit_is_refused_naming_its_size_and_the_limit(
    tmp_path: Path,
) -> None:
    path = tmp_path / "params.dat"
    path.write_bytes(encode_parameters({1: b"x" * (1 << 20)}))
    h = ComponentHarness(PrmDb, init={"path": str(path)})
    assert h.invoke("getPrm", 0, 1) == (ParamValid.INVALID, b"")
    size = path.stat().st_size
    assert h.events["PrmFileReadError"][0].args[1] == (
        f"{size} bytes, more than the limit of 1048576 bytes (1 MiB)"
    )
    assert getattr(prmdb, "MAX_PARAMETER_FILE_BYTES", None) == 1 << 20


async def test_a_table_over_the_size_limit_is_not_saved(tmp_path: Path) -> None:
    path = tmp_path / "params.dat"
    h = ComponentHarness(PrmDb, init={"path": str(path)})
    h.invoke("setPrm", 0, 1, b"x" * (1 << 20))
    h.dispatch_all()
    async with h.running():
        h.send_cmd("PRM_SAVE_FILE")
        h.dispatch_all()
        await h.advance(0)
    h.assert_cmd_response(0, "PRM_SAVE_FILE", CmdResponse.EXECUTION_ERROR)
    assert not path.exists()
    (refused,) = h.events["PrmFileWriteError"]
    size = len(encode_parameters({1: b"x" * (1 << 20)}))
    assert refused.text == (
        f"Parameter file {path} not written: {size} bytes, more than the limit of 1048576 bytes "
        "(1 MiB)"
    )


async def test_save_runs_off_the_loop_while_the_deployment_answers(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    release, writing = threading.Event(), threading.Event()
    write = files.write_atomic

    def slow_write(*args: Any, **kwargs: Any) -> Path:
        writing.set()
        release.wait(3.0)  # a slow disk's fsync: on the event loop, everything would wait
        return write(*args, **kwargs)

    monkeypatch.setattr(f"{prmdb.__name__}.write_atomic", slow_write)
    dep = ref_deployment(tmp_path, prmDb={"path": str(tmp_path / "p.dat")})
    async with dep.running():
        saving = asyncio.ensure_future(dep.command("prmDb.PRM_SAVE_FILE"))
        for _ in range(200):
            if writing.is_set():
                break
            await asyncio.sleep(0.01)
        assert await asyncio.wait_for(dep.command("cmdDisp.CMD_NO_OP"), 2) is CmdResponse.OK
        assert not saving.done()
        release.set()
        assert await asyncio.wait_for(saving, 10) is CmdResponse.OK
    assert decode_parameters((tmp_path / "p.dat").read_bytes()) == {}


async def test_save_does_not_replace_what_is_not_a_regular_file(tmp_path: Path) -> None:
    fifo = tmp_path / "params.fifo"  # as /dev/zero would be: never replaced by a regular file
    os.mkfifo(fifo)
    _feed_if_opened(fifo)
    h = ComponentHarness(PrmDb, init={"path": str(fifo)})
    h.invoke("setPrm", 0, 1, b"x")
    h.dispatch_all()
    async with h.running():
        h.send_cmd("PRM_SAVE_FILE")
        h.dispatch_all()
        await h.advance(0)
    h.assert_cmd_response(0, "PRM_SAVE_FILE", CmdResponse.EXECUTION_ERROR)
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    assert h.events["PrmFileWriteError"][0].text == (
        f"Parameter file {fifo} not written: not a regular file (a FIFO)"
    )
    h.component.shutdown()  # the shutdown save refuses it too
    assert stat.S_ISFIFO(fifo.stat().st_mode) and len(h.events["PrmFileWriteError"]) == 2
