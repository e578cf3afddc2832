"""NASA's own fprime-gds (4.4.1) commands a fprimepy deployment and sees its events and telemetry.

fprime-gds is the TCP server (``--ip-address 127.0.0.1 --ip-port PORT``, headless ``-n -g none``,
its own ZeroMQ sockets in the test's folder); ``fprimepy run --gds`` connects to it like F Prime's
``Drv.TcpClient``; ``fprime-cli`` sends the command and reads the event and the channel. Events are
time-tagged with today's date (workstation time is Unix time), and ``fprime-cli events`` following
the events (no ``-t``: with ``-t SECONDS`` it waits for a single event) prints every one of them.
"""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import subprocess
import sys
import threading
import time
from datetime import datetime
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.gds.framing import CcsdsFraming
from tests.gds.gdskit import REF, ROOT, free_port, sequencer_topology, stop_process_group

BIN = Path(sys.executable).parent
HAVE_GDS = importlib.util.find_spec("fprime_gds") is not None and (BIN / "fprime-gds").exists()
needs_gds = pytest.mark.skipif(
    not HAVE_GDS, reason="fprime-gds is not installed (pip install fprime-gds==4.4.1)"
)


def _today() -> set[str]:
    """Today's local date (fprime-cli shows time tags in local time), and tomorrow's near midnight."""
    return {datetime.fromtimestamp(time.time() + d).date().isoformat() for d in (0, 120)}


def _event_lines(out: str) -> list[str]:
    """fprime-cli's event lines: ``2026-12-17T05:06:39.300000: counter.CountSet (4609) ...``."""
    return [line for line in out.splitlines() if " EventSeverity." in line]


def _gds(folder: Path, port: int, common: list[str], *launch: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [
            str(BIN / "fprime-gds"),
            *(launch or ("-n",)),
            "-g",
            "none",
            "--framing-selection",
            "fprime",
            "--ip-address",
            "127.0.0.1",
            "--ip-port",
            str(port),
            "-l",
            str(folder / "logs"),
            *common,
        ],
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )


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
    port = free_port()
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
    today = _today()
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
        # the real clock's time tags are Unix time: fprime-gds dates them today, not 1970-01-01
        today |= _today()
        [count_set] = _event_lines(out)
        assert count_set[:10] in today and count_set[10] == "T", out
        after = _cli(tmp_path, "channels", *common, "-c", "counter", "-t", "20")
        value = int(after.strip().splitlines()[-1].split()[-1])
        assert value >= 777, after
        if framing == "fprime":
            _gds_test_api(tmp_path, common)
    finally:
        if fsw is not None:
            stop_process_group(fsw)
        stop_process_group(gds)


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


@needs_gds
def test_fprime_cli_events_prints_every_event_of_a_virtual_time_deployment(tmp_path: Path) -> None:
    """On ``--virtual-time`` (with nothing periodic, its time stands still) every event has the
    same instant: fprime-gds still dates them today (the virtual epoch is the wall-clock start) and
    ``fprime-cli events``, which shows next only an event later than the last one shown, prints
    all of them (their tags go down a microsecond apart)."""
    topology = sequencer_topology(tmp_path)
    dictionary = tmp_path / "SeqRefTopologyDictionary.json"
    assert main(["dict", str(topology), "-o", str(dictionary)]) == 0
    port = free_port()
    zmq = ["--zmq-transport", f"ipc://{tmp_path}/zin", f"ipc://{tmp_path}/zout"]
    common = ["--dictionary", str(dictionary), *zmq]
    today = _today()
    gds = _gds(tmp_path, port, common)
    fsw: subprocess.Popen[bytes] | None = None
    watcher: subprocess.Popen[str] | None = None
    lines: list[str] = []
    try:
        time.sleep(3)  # the GDS starts its middleware, comm and plugin processes
        fsw = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "fprimepy.cli",
                "run",
                str(topology),
                "--gds",
                f"127.0.0.1:{port}",
                "--virtual-time",
                "--quiet",
                "--log-dir",
                str(tmp_path / "fsw"),
            ],
            cwd=tmp_path,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        watcher = subprocess.Popen(
            [str(BIN / "fprime-cli"), "events", *common],  # no filter, no -t: follow until Ctrl-C
            cwd=tmp_path,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        stdout = watcher.stdout
        assert stdout is not None

        def read() -> None:
            for line in stdout:
                lines.append(line)

        reader = threading.Thread(target=read, daemon=True)
        reader.start()

        def printed(text: str) -> int:
            return sum(text in line for line in list(lines))

        # the watcher subscribes after a moment: a NO-OP until it shows one
        for _ in range(10):
            _cli(tmp_path, "command-send", *common, "cmdDisp.CMD_NO_OP")
            time.sleep(1.0)
            if printed("cmdDisp.OpCodeCompleted"):
                break
        for value in (11, 12, 13):
            _cli(
                tmp_path, "command-send", *common, "counter.Counter_Set", "--arguments", str(value)
            )
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and printed("Opcode 1202 completed") < 3:
            time.sleep(0.2)
        time.sleep(1.0)
        watcher.send_signal(signal.SIGINT)  # fprime-cli stops following on KeyboardInterrupt
        watcher.wait(timeout=30)
        reader.join(timeout=10)
    finally:
        if watcher is not None:
            if watcher.poll() is None:
                watcher.kill()
                watcher.wait(timeout=5)
            if watcher.stdout is not None:
                watcher.stdout.close()
        if fsw is not None:
            stop_process_group(fsw)
        stop_process_group(gds)
    out = "".join(lines)
    shown = _event_lines(out)
    assert all(f"Count set to {v}" in out for v in (11, 12, 13)), out
    # every event the deployment sent from the first one shown on, in order, none left out
    logged = [
        json.loads(line) for line in (tmp_path / "fsw" / "events.jsonl").read_text().splitlines()
    ]
    sent = [f"{e['component']}.{e['event']} ({e['id']})" for e in logged]
    names = [line.split(": ", 1)[1].split(")", 1)[0] + ")" for line in shown]
    assert len(names) >= 10 and sent[-len(names) :] == names, out
    assert {line[:10] for line in shown} <= today | _today(), out
