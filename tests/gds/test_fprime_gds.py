"""NASA's own fprime-gds (4.4.1) commands a fprimepy deployment and sees its events and telemetry.

fprime-gds is the TCP server (``--ip-address 127.0.0.1 --ip-port PORT``, headless ``-n -g none``,
its own ZeroMQ sockets in the test's folder); ``fprimepy run --gds`` connects to it like F Prime's
``Drv.TcpClient``; ``fprime-cli`` sends the command and reads the event and the channel.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.gds.framing import CcsdsFraming
from tests.gds.gdskit import REF, ROOT

BIN = Path(sys.executable).parent
HAVE_GDS = importlib.util.find_spec("fprime_gds") is not None and (BIN / "fprime-gds").exists()
needs_gds = pytest.mark.skipif(
    not HAVE_GDS, reason="fprime-gds is not installed (pip install fprime-gds==4.4.1)"
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _stop(proc: subprocess.Popen[bytes]) -> None:
    """Stop a process this test started, and its children (it leads its own process group)."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=5)
    # the GDS's comm and plugin processes share the group and may outlive its parent
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)


def _cli(folder: Path, *args: str, timeout: float = 30) -> str:
    done = subprocess.run(
        [str(BIN / "fprime-cli"), *args],
        cwd=folder,  # fprime-cli writes its logs to ./logs
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    return done.stdout + done.stderr


API_TEST = """\
def test_the_gds_test_api_drives_fprimepy(fprime_test_api):
    api = fprime_test_api
    assert api.await_telemetry("counter.Count", timeout=10) is not None
    api.send_and_assert_command("cmdDisp.CMD_NO_OP", timeout=10)
    api.send_and_assert_command("counter.Counter_Set", ["12"], timeout=10)
    api.send_and_assert_event(
        "signalGen.SignalGen_Settings", ["1.5", "0.5", "TRIANGLE"], ["signalGen.SettingsChanged"],
        timeout=10,
    )
    api.await_telemetry("signalGen.Type", "TRIANGLE", start=0, timeout=10)
"""


def _gds_test_api(folder: Path, common: list[str]) -> None:
    """fprime-gds's pytest Test API (``fprime_test_api``), whose ``send_and_assert_command`` waits
    for ``cmdDisp.OpCodeDispatched`` then ``cmdDisp.OpCodeCompleted``."""
    test = folder / "api" / "test_api.py"
    test.parent.mkdir()
    test.write_text(API_TEST)
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "--rootdir",
            str(test.parent),
            str(test),
            "--logs",
            str(folder / "api-logs"),
            *common,
        ],
        cwd=test.parent,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "1 passed" in done.stdout


@needs_gds
@pytest.mark.parametrize("framing", ["fprime", "ccsds"])
def test_fprime_gds_commands_a_fprimepy_deployment(tmp_path: Path, framing: str) -> None:
    dictionary = tmp_path / "RefTopologyDictionary.json"
    assert main(["dict", str(REF), "-o", str(dictionary)]) == 0
    port = _free_port()
    zmq = ["--zmq-transport", f"ipc://{tmp_path}/zin", f"ipc://{tmp_path}/zout"]
    selection = "fprime" if framing == "fprime" else "space-packet-space-data-link"
    common = ["--dictionary", str(dictionary), *zmq]
    if framing == "fprime":
        # fprime-gds launches the deployment itself, as it launches F Prime apps: <app> -p PORT -a ADDR
        app = tmp_path / "fprimepy-ref"
        app.write_text(
            f"#!/bin/sh\nPYTHONPATH={ROOT} exec {sys.executable} -m fprimepy.cli run {REF} "
            f'--framing fprime --quiet --duration 90 "$@"\n'
        )
        app.chmod(0o755)
        launch = ["-d", str(tmp_path), "--app", str(app)]
    else:
        launch = ["-n"]
    gds = subprocess.Popen(
        [
            str(BIN / "fprime-gds"),
            *launch,
            "-g",
            "none",
            "--framing-selection",
            selection,
            "--ip-address",
            "127.0.0.1",
            "--ip-port",
            str(port),
            "-l",
            str(tmp_path / "logs"),
            *common,
        ],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    fsw: subprocess.Popen[bytes] | None = None
    try:
        time.sleep(3)  # the GDS starts its middleware, comm and plugin processes
        if framing == "ccsds":
            fsw = subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "fprimepy.cli",
                    "run",
                    str(REF),
                    "--gds",
                    f"127.0.0.1:{port}",
                    "--framing",
                    framing,
                    "--quiet",
                    "--duration",
                    "90",
                ],
                cwd=tmp_path,
                env={**os.environ, "PYTHONPATH": str(ROOT)},
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
        # telemetry flows: the counter ticks once a second
        first = _cli(tmp_path, "channels", *common, "-c", "counter", "-t", "20")
        assert "counter.Count (4608)" in first, first
        watcher = subprocess.Popen(
            [str(BIN / "fprime-cli"), "events", *common, "-t", "30", "-s", "Count set to 777"],
            cwd=tmp_path,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        try:
            # the watcher needs a moment to subscribe; the command is idempotent
            for _ in range(10):
                time.sleep(1.5)
                _cli(tmp_path, "command-send", *common, "counter.Counter_Set", "--arguments", "777")
                if watcher.poll() is not None:
                    break
            out, _ = watcher.communicate(timeout=30)
        finally:
            if watcher.poll() is None:
                watcher.kill()
                watcher.wait(timeout=5)
        assert (
            "counter.CountSet (4609)" in out
            and "EventSeverity.ACTIVITY_HI : Count set to 777" in out
        ), out
        after = _cli(tmp_path, "channels", *common, "-c", "counter", "-t", "20")
        value = int(after.strip().splitlines()[-1].split()[-1])
        assert value >= 777, after
        if framing == "fprime":
            _gds_test_api(tmp_path, common)
    finally:
        if fsw is not None:
            _stop(fsw)
        _stop(gds)


def test_fprime_gds_ccsds_deframer_reads_our_tm_frames() -> None:
    pytest.importorskip("fprime_gds", reason="fprime-gds is not installed")
    from fprime_gds.common.communication.ccsds.chain import SpacePacketSpaceDataLinkFramerDeframer

    theirs = SpacePacketSpaceDataLinkFramerDeframer(scid=0x44, vcid=1, frame_size=1024)
    ours = CcsdsFraming("flight")
    packets = [b"\x00\x02" + bytes([i % 256]) * (300 + 97 * i) for i in range(6)]
    frames = ours.frame_many(packets[:3]) + ours.frame_many(packets[3:])
    got, rest, discarded = theirs.deframe_all(frames, no_copy=False)
    assert got == packets and rest == b"" and discarded == b""
    assert ours.deframe(theirs.frame(b"\x00\x00\x00\x00\x01\x00")) == [b"\x00\x00\x00\x00\x01\x00"]
