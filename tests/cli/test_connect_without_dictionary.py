"""``fprimepy cmd|seq run --connect`` against a ``fprimepy run --serve`` of a generated mission,
with no dictionary file: the server sends its own; a peer that cannot: a one-line error, exit 2."""

from __future__ import annotations

import os
import selectors
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from fprimepy.cli import main

ROOT = Path(__file__).resolve().parents[2]
RESCAP = ROOT / "specs" / "rescap" / "rescap.yaml"
FPRIMEPY = (sys.executable, "-m", "fprimepy.cli")
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONUNBUFFERED": "1"}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def read_line_until(proc: subprocess.Popen[str], text: str, within: float) -> str:
    """The first line of ``proc``'s output containing ``text`` (bounded wait)."""
    assert proc.stdout is not None
    deadline = time.monotonic() + within
    with selectors.DefaultSelector() as selector:
        selector.register(proc.stdout, selectors.EVENT_READ)
        while (left := deadline - time.monotonic()) > 0:
            if not selector.select(left):
                break
            line = proc.stdout.readline()
            if not line:
                break
            if text in line:
                return line
    raise AssertionError(f"{text!r} never came from the server")


def stop(proc: subprocess.Popen[str]) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=5)
    if proc.stdout is not None:
        proc.stdout.close()


@pytest.fixture(scope="module")
def mission(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``fprimepy generate specs/rescap/rescap.yaml -d dep --autostart 1`` in a fresh folder."""
    folder = tmp_path_factory.mktemp("rescap")
    done = subprocess.run(
        [*FPRIMEPY, "generate", str(RESCAP), "-d", "dep", "--autostart", "1"],
        cwd=folder,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return folder


@pytest.fixture(scope="module")
def served(mission: Path) -> Iterator[str]:
    """``fprimepy run dep/topology.yaml --serve 127.0.0.1:PORT``; yields ``127.0.0.1:PORT``."""
    port = free_port()
    serve = ["--serve", f"127.0.0.1:{port}", "--quiet", "--duration", "300"]  # stops if orphaned
    proc = subprocess.Popen(
        [*FPRIMEPY, "run", "dep/topology.yaml", *serve],
        cwd=mission,
        env=ENV,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        read_line_until(proc, f"serving on 127.0.0.1:{port}", within=60)
        yield f"127.0.0.1:{port}"
    finally:
        stop(proc)


@pytest.fixture(autouse=True)
def no_dictionary_anywhere(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv("FPRIMEPY_DICTIONARY", raising=False)
    monkeypatch.chdir(tmp_path)  # no dictionary file at hand either


def test_cmd_connect_gets_the_dictionary_from_the_server(
    served: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["cmd", "--connect", served, "cmdDisp.CMD_NO_OP"]) == 0
    assert "cmdDisp.CMD_NO_OP: OK" in capsys.readouterr().out
    argv = ["cmd", "--connect", served, "cmdDisp.CMD_NO_OP_STRING", "hello world"]
    assert main(argv) == 0
    assert main(["cmd", "--connect", served, "envManager.SET_ENV", "ground_casualty", "true"]) == 0


def test_cmd_connect_sets_the_sensor_whose_enum_value_is_zero_by_name(
    served: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """The README's ``fprimepy cmd --connect 127.0.0.1:PORT envManager.SET_ENV enemy true``:
    ``EnvSensor.enemy`` is 0, and the dictionary comes from the server."""
    assert main(["cmd", "--connect", served, "envManager.SET_ENV", "enemy", "true"]) == 0
    assert "envManager.SET_ENV: OK" in capsys.readouterr().out


def test_cmd_connect_checks_the_command_against_the_servers_dictionary(
    served: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["cmd", "--connect", served, "cmdDisp.CMD_NOOP"]) == 2
    err = capsys.readouterr().err
    assert "unknown command 'cmdDisp.CMD_NOOP'; did you mean 'cmdDisp.CMD_NO_OP'?" in err
    assert "Traceback" not in err


def test_a_dictionary_file_still_overrides_the_servers(
    served: str, mission: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dictionary = tmp_path / "dict.json"
    done = subprocess.run(
        [*FPRIMEPY, "dict", "dep/topology.yaml", "-o", str(dictionary)],
        cwd=mission,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    base = ["cmd", "--connect", served, "--dictionary", str(dictionary)]
    assert main([*base, "cmdDisp.CMD_NO_OP"]) == 0
    assert main([*base, "cmdDisp.NOT_THERE"]) == 2  # checked before connecting, against the file


def test_seq_run_connect_gets_the_dictionary_from_the_server(
    served: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "plan.seq"
    plan.write_text('R0.1 cmdDisp.CMD_NO_OP\nR0.1 cmdDisp.CMD_NO_OP_STRING "two words"\n')
    assert main(["seq", "run", str(plan), "--connect", served]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith(f"{plan}:1 cmdDisp.CMD_NO_OP: OK")
    assert lines[1].endswith(f"{plan}:2 cmdDisp.CMD_NO_OP_STRING: OK")
    assert lines[2] == f"sequence {plan}: done"


def test_seq_run_connect_reports_a_bad_line_before_sending_anything(
    served: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "plan.seq"
    plan.write_text("R0.1 cmdDisp.CMD_NO_OP\nR0.1 cmdDisp.CMD_NO_OPP\n")
    assert main(["seq", "run", str(plan), "--connect", served]) == 2
    captured = capsys.readouterr()
    assert f"{plan}:2" in captured.err and "did you mean 'cmdDisp.CMD_NO_OP'?" in captured.err
    assert "cmdDisp.CMD_NO_OP: OK" not in captured.out


class SilentPeer:
    """A TCP peer that accepts and never answers (an old server, a fprime-gds-like peer)."""

    def __init__(self) -> None:
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.port: int = self.sock.getsockname()[1]
        self.accepted: list[socket.socket] = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        try:
            while True:
                conn, _ = self.sock.accept()
                conn.sendall(b"sitting well")
                self.accepted.append(conn)
        except OSError:
            return

    def close(self) -> None:
        for conn in self.accepted:
            conn.close()
        self.sock.close()
        self.thread.join(timeout=5)


@pytest.fixture
def silent_peer() -> Iterator[SilentPeer]:
    peer = SilentPeer()
    try:
        yield peer
    finally:
        peer.close()


def test_cmd_connect_to_a_peer_without_the_dictionary_is_a_one_line_error(
    silent_peer: SilentPeer, capsys: pytest.CaptureFixture[str]
) -> None:
    where = f"127.0.0.1:{silent_peer.port}"
    started = time.monotonic()
    argv = ["cmd", "--connect", where, "--timeout", "1", "cmdDisp.CMD_NO_OP"]
    assert main(argv) == 2
    assert time.monotonic() - started < 10
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"error: {where} sent no dictionary within 1 s")
    assert "--dictionary FILE" in err


@pytest.mark.slow
def test_seq_run_connect_to_a_peer_without_the_dictionary_is_a_one_line_error(
    silent_peer: SilentPeer, tmp_path: Path
) -> None:
    plan = tmp_path / "plan.seq"
    plan.write_text("R0.1 cmdDisp.CMD_NO_OP\n")
    where = f"127.0.0.1:{silent_peer.port}"
    done = subprocess.run(
        [*FPRIMEPY, "seq", "run", str(plan), "--connect", where],
        env={k: v for k, v in ENV.items() if k != "FPRIMEPY_DICTIONARY"},
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert done.returncode == 2
    assert done.stderr.startswith(f"error: {where} sent no dictionary within 5 s")
    assert done.stderr.count("\n") == 1 and "--dictionary FILE" in done.stderr
