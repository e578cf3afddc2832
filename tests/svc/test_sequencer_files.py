"""The sequencer's files: CS_RUN reads and checks a sequence off the event loop, and refuses what is
not a small regular file (issue #14)."""

from __future__ import annotations

import asyncio
import contextlib
import os
import threading
import time
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord, VirtualClock, files
from fprimepy.components.svc import sequencer
from fprimepy.topology import Deployment, load_topology
from tests.gds.gdskit import sequencer_topology


def _feed_if_opened(fifo: Path, seconds: float = 5.0) -> None:
    """Write a line into ``fifo`` once someone opens it to read, so that a blocking reader ends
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
                os.write(fd, b"R0 cmdDisp.CMD_NO_OP\n")
            os.close(fd)
            return

    threading.Thread(target=feed, daemon=True).start()


@pytest.mark.parametrize(
    ("special", "reason"),
    [
        ("fifo", "not a regular file (a FIFO)"),
        ("/dev/zero", "not a regular file (a character device)"),
        ("big", "more than the limit of 1048576 bytes (1 MiB)"),
    ],
)
async def test_cs_run_refuses_what_is_not_a_small_regular_file_and_the_deployment_answers(
    tmp_path: Path, special: str, reason: str
) -> None:
    path = Path(special)
    if special == "fifo":
        path = tmp_path / "plan.fifo"
        os.mkfifo(path)
        _feed_if_opened(path)
    elif special == "big":
        path = tmp_path / "big.seq"
        path.write_text("R0 cmdDisp.CMD_NO_OP\n" * 60_000)  # 1.3 MB
    dep = Deployment(load_topology(sequencer_topology(tmp_path)), clock=VirtualClock(autojump=True))
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        run = dep.command("cmdSeq.CS_RUN", [str(path)])
        assert await asyncio.wait_for(run, 10) is CmdResponse.EXECUTION_ERROR
        assert await asyncio.wait_for(dep.command("cmdDisp.CMD_NO_OP"), 5) is CmdResponse.OK
    (invalid,) = [e for e in seen if e.name == "CS_FileInvalid"]
    assert f"{path}: " in invalid.text and reason in invalid.text
    assert [e.name for e in seen].count("NoOpReceived") == 1  # only the one sent directly
    assert getattr(sequencer, "MAX_SEQUENCE_BYTES", None) == 1 << 20


async def test_cs_run_reads_off_the_loop_while_the_deployment_answers(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plan = tmp_path / "plan.seq"
    plan.write_text("R0 cmdDisp.CMD_NO_OP\n")
    release, reading = threading.Event(), threading.Event()
    read = files.read_limited

    def slow_read(path: str, limit: int) -> bytes:
        reading.set()
        release.wait(3.0)  # a slow disk: on the event loop, everything would wait
        return read(path, limit)

    monkeypatch.setattr(f"{sequencer.__name__}.read_limited", slow_read, raising=False)
    dep = Deployment(load_topology(sequencer_topology(tmp_path)), clock=VirtualClock(autojump=True))
    async with dep.running():
        running = asyncio.ensure_future(dep.command("cmdSeq.CS_RUN", [str(plan)]))
        for _ in range(200):
            if reading.is_set():
                break
            await asyncio.sleep(0.01)
        assert reading.is_set()
        assert await asyncio.wait_for(dep.command("cmdDisp.CMD_NO_OP"), 2) is CmdResponse.OK
        assert not running.done()
        release.set()
        assert await asyncio.wait_for(running, 10) is CmdResponse.OK
