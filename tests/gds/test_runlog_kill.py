"""``fprimepy run --log-dir``: the logs are written through, so kill -9 loses nothing acknowledged."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.gds.gdskit import REF, free_port, stop_process_group

ROOT = Path(__file__).resolve().parents[2]


def _wait_for_port(proc: subprocess.Popen[bytes], port: int, seconds: float = 60.0) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the deployment ended before serving"
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            return
        except OSError:
            time.sleep(0.1)
    raise AssertionError(f"nothing served on 127.0.0.1:{port} within {seconds} s")


@pytest.mark.slow
def test_the_events_of_an_acknowledged_command_survive_kill_9(tmp_path: Path) -> None:
    log, port = tmp_path / "log", free_port()
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    server = subprocess.Popen(
        [
            *(sys.executable, "-m", "fprimepy.cli", "run", str(REF), "--quiet"),
            *("--serve", f"127.0.0.1:{port}", "--log-dir", str(log)),
        ],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        _wait_for_port(server, port)
        sent = subprocess.run(
            [
                *(sys.executable, "-m", "fprimepy.cli", "cmd"),
                *("--connect", f"127.0.0.1:{port}", "--timeout", "20", "cmdDisp.CMD_NO_OP"),
            ],
            cwd=tmp_path,
            env=env,
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert sent.returncode == 0, sent.stdout + sent.stderr
        assert "cmdDisp.CMD_NO_OP: OK" in sent.stdout
        os.killpg(server.pid, signal.SIGKILL)  # no shutdown hook, no flush at exit
        server.wait(timeout=10)
    finally:
        stop_process_group(server)
    events = [json.loads(line) for line in (log / "events.jsonl").read_text().splitlines()]
    names = [f"{e['component']}.{e['event']}" for e in events]
    assert "cmdDisp.NoOpReceived" in names, names
    completed = [e for e in events if e["event"] == "OpCodeCompleted"]
    assert completed, names  # the command's answer, logged before it was sent to the client
    telemetry = (log / "telemetry.jsonl").read_text().splitlines()
    assert telemetry and all(json.loads(line)["channel"] for line in telemetry)
