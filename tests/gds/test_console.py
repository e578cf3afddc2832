"""The console: completion, in-place explanations, filters, and the real full-screen app driven
in a terminal (tmux)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from rich.console import Console

from fprimepy import EventRecord, Severity, Time
from fprimepy.gds.completion import CommandCompleter
from fprimepy.gds.console import ConsoleState
from fprimepy.gds.dictionary import Dictionary
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF, ROOT


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


def plain(renderable: object, width: int = 100) -> str:
    console = Console(file=None, width=width, color_system=None, record=True)
    with console.capture() as capture:
        console.print(renderable)
    return capture.get()


def test_completion_of_names_verbs_and_enum_values(ref_dict: Dictionary) -> None:
    c = CommandCompleter(ref_dict)
    assert [v for v, _ in c.candidates("counter.Cou")] == ["counter.Counter_Set"]
    assert [v for v, _ in c.candidates("he")] == ["help"]
    assert [v for v, _ in c.candidates("signalGen.SignalGen_Settings 1 2 ")] == [
        "SINE",
        "SQUARE",
        "TRIANGLE",
    ]
    assert [v for v, _ in c.candidates("signalGen.SignalGen_Settings 1 2 sq")] == ["SQUARE"]
    assert c.candidates("signalGen.SignalGen_Settings 1 ") == []  # a number: nothing to offer
    assert [v for v, _ in c.candidates("filter severity WARN")] == ["WARNING_HI", "WARNING_LO"]
    assert [v for v, _ in c.candidates("help cmdDisp.CMD_NO_OP")] == [
        "cmdDisp.CMD_NO_OP",
        "cmdDisp.CMD_NO_OP_STRING",
    ]


def test_a_bad_command_is_explained_in_place_with_a_caret(ref_dict: Dictionary) -> None:
    state = ConsoleState(ref_dict)
    assert state.parse("signalGen.SignalGen_Settings 1 2 SQURE") is None
    assert plain(state.status).splitlines() == [
        "cmd> signalGen.SignalGen_Settings 1 2 SQURE",
        "                                      ^ type must be one of SINE, SQUARE, TRIANGLE, not 'SQURE'",
    ]
    assert state.parse("counter.Countr_Set 1") is None
    assert "did you mean 'counter.Counter_Set'?" in plain(state.status)
    parsed = state.parse("signalGen.SignalGen_Settings 1.5 0.5 triangle")
    assert parsed is not None and parsed[1][2].name == "TRIANGLE"


def test_help_shows_the_arguments_and_enum_values(ref_dict: Dictionary) -> None:
    state = ConsoleState(ref_dict)
    state.help("signalGen.SignalGen_Settings")
    assert plain(state.status).splitlines() == [
        "signalGen.SignalGen_Settings(frequency: F32, amplitude: F32, type: SignalType)  opcode 0x1011, async",
        "  Set frequency (Hz), amplitude and shape.",
        "  frequency: F32",
        "  amplitude: F32",
        "  type: SignalType = SINE | SQUARE | TRIANGLE",
    ]


def test_filters_and_scroll_back_choose_the_visible_events(ref_dict: Dictionary) -> None:
    state = ConsoleState(ref_dict)
    for i in range(10):
        severity = Severity.WARNING_HI if i % 5 == 0 else Severity.ACTIVITY_HI
        instance = "counter" if i % 2 else "cmdDisp"
        state.add_event(EventRecord(i, instance, f"E{i}", severity, Time(i), (), f"text {i}"))

    def shown() -> list[str]:
        return [t.plain.split()[-1] for t in state.visible(4)]

    assert shown() == ["6", "7", "8", "9"]
    state.scroll = 3
    assert shown() == ["3", "4", "5", "6"]
    state.set_filter(["severity", "WARNING_HI"])
    assert shown() == ["0", "5"]
    state.set_filter(["component", "counter"])
    assert shown() == ["5"]
    state.set_filter(["component", "nobody"])
    assert "no component 'nobody'" in plain(state.status)
    state.set_filter(["clear"])
    state.set_filter(["text", "text 7"])
    assert shown() == ["7"]


Capture = Callable[[], str]


def _wait_for(capture: Capture, pattern: str, seconds: float = 15.0) -> str:
    deadline = time.monotonic() + seconds
    screen = capture()
    while time.monotonic() < deadline:
        screen = capture()
        if re.search(pattern, screen):
            return screen
        time.sleep(0.1)
    raise AssertionError(f"{pattern!r} never appeared on the screen:\n{screen}")


@pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")
def test_the_real_console_in_a_terminal(tmp_path: Path) -> None:
    socket_name = f"fprimepy-test-{os.getpid()}"
    tmux = ["tmux", "-L", socket_name]
    command = (
        f"cd {tmp_path} && PYTHONPATH={ROOT} {sys.executable} -m fprimepy.cli gds {REF} "
        f"--log-dir {tmp_path / 'run'} 2> {tmp_path / 'stderr.txt'}"
    )
    subprocess.run(
        [*tmux, "new-session", "-d", "-s", "gds", "-x", "140", "-y", "40", command],
        check=True,
        timeout=10,
    )

    def capture() -> str:
        done = subprocess.run(
            [*tmux, "capture-pane", "-p", "-t", "gds"], capture_output=True, text=True, timeout=10
        )
        return done.stdout

    def keys(*k: str) -> None:
        subprocess.run([*tmux, "send-keys", "-t", "gds", *k], check=True, timeout=10)

    try:
        screen = _wait_for(capture, r"counter\.Count\s+\d+")
        before = int(re.search(r"counter\.Count\s+(\d+)", screen).group(1))  # type: ignore[union-attr]
        assert "OpCodeRegistered" in screen and "Telemetry" in screen
        keys("counter.Cou", "Tab")
        _wait_for(capture, r"cmd> counter\.Counter_Set")
        keys(" 420", "Enter")
        screen = _wait_for(capture, r"counter\.Counter_Set: OK")
        assert "counter.CountSet: Count set to 420" in screen
        assert "cmdDisp.OpCodeCompleted: Opcode 1202 completed" in screen
        screen = _wait_for(capture, r"counter\.Count\s+42\d")
        after = int(re.search(r"counter\.Count\s+(\d+)", screen).group(1))  # type: ignore[union-attr]
        assert before < 10 and after >= 420
        keys("signalGen.SignalGen_Settings 1 2 SQURE", "Enter")
        screen = _wait_for(capture, r"\^ type must be one of SINE, SQUARE, TRIANGLE")
        assert "cmd> signalGen.SignalGen_Settings 1 2 SQURE" in screen.splitlines()[-1]  # kept
        keys("C-u", "Up", "Up")  # history
        _wait_for(capture, r"cmd> counter\.Counter_Set 420")
        keys("C-u", "quit", "Enter")
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            alive = subprocess.run(
                [*tmux, "has-session", "-t", "gds"], capture_output=True, timeout=10
            )
            if alive.returncode != 0:
                break
            time.sleep(0.1)
        assert alive.returncode != 0, "the console did not quit"
    finally:
        subprocess.run([*tmux, "kill-server"], capture_output=True, timeout=10)
    assert (tmp_path / "stderr.txt").read_text() == ""
    commands = [
        json.loads(line) for line in (tmp_path / "run" / "commands.jsonl").read_text().splitlines()
    ]
    assert [(c["command"], c["args"], c["response"]) for c in commands] == [
        ("counter.Counter_Set", [420], "OK")
    ]
    events = (tmp_path / "run" / "events.jsonl").read_text()
    assert '"text": "Count set to 420"' in events


@pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")
def test_the_console_attached_to_a_serving_deployment_runs_a_sequence(tmp_path: Path) -> None:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "fprimepy.cli",
            "run",
            str(REF),
            "--serve",
            f"127.0.0.1:{port}",
            "--quiet",
            "--duration",
            "60",
        ],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    (tmp_path / "plan.seq").write_text("R0.2 counter.Counter_Set 900\nR0.2 cmdDisp.CMD_NO_OP\n")
    socket_name = f"fprimepy-test-{os.getpid()}-connect"
    tmux = ["tmux", "-L", socket_name]
    try:
        assert server.stdout is not None
        assert f"serving on 127.0.0.1:{port}" in server.stdout.readline()
        command = (
            f"cd {tmp_path} && PYTHONPATH={ROOT} {sys.executable} -m fprimepy.cli gds "
            f"--connect 127.0.0.1:{port} --dictionary {REF} --log-dir {tmp_path / 'run'}"
        )
        subprocess.run(
            [*tmux, "new-session", "-d", "-s", "gds", "-x", "140", "-y", "40", command],
            check=True,
            timeout=10,
        )

        def capture() -> str:
            return subprocess.run(
                [*tmux, "capture-pane", "-p", "-t", "gds"],
                capture_output=True,
                text=True,
                timeout=10,
            ).stdout

        _wait_for(capture, r"counter\.Count\s+\d+")
        subprocess.run(
            [*tmux, "send-keys", "-t", "gds", "seq run plan.seq", "Enter"], check=True, timeout=10
        )
        screen = _wait_for(capture, r"sequence plan\.seq done: 2 command\(s\) OK")
        assert "plan.seq:1 counter.Counter_Set: OK" in screen
        assert "counter.CountSet: Count set to 900" in screen
        assert "cmdDisp.NoOpReceived: Received a NO-OP command" in screen
        _wait_for(capture, r"counter\.Count\s+90\d")
        subprocess.run([*tmux, "send-keys", "-t", "gds", "C-c"], check=True, timeout=10)
    finally:
        subprocess.run([*tmux, "kill-server"], capture_output=True, timeout=10)
        server.terminate()
        server.wait(timeout=10)
        if server.stdout is not None:
            server.stdout.close()
    commands = (tmp_path / "run" / "commands.jsonl").read_text().splitlines()
    assert [json.loads(c)["command"] for c in commands] == [
        "counter.Counter_Set",
        "cmdDisp.CMD_NO_OP",
    ]


@pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")
def test_the_console_attached_without_a_dictionary_file_uses_the_servers(tmp_path: Path) -> None:
    """``fprimepy gds --connect`` of a generated mission, with no dictionary file anywhere."""
    import socket

    env = {k: v for k, v in os.environ.items() if k != "FPRIMEPY_DICTIONARY"}
    env["PYTHONPATH"] = str(ROOT)
    rescap = ROOT / "specs" / "rescap" / "rescap.yaml"
    generate = [sys.executable, "-m", "fprimepy.cli", "generate", str(rescap), "-d", "dep"]
    done = subprocess.run(
        [*generate, "--autostart", "1"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    serve = ["--serve", f"127.0.0.1:{port}", "--quiet", "--duration", "120"]
    server = subprocess.Popen(
        [sys.executable, "-m", "fprimepy.cli", "run", "dep/topology.yaml", *serve],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    client = tmp_path / "client"  # the console runs where no dictionary is
    client.mkdir()
    socket_name = f"fprimepy-test-{os.getpid()}-nodict"
    tmux = ["tmux", "-L", socket_name]
    try:
        assert server.stdout is not None
        assert f"serving on 127.0.0.1:{port}" in server.stdout.readline()
        command = (
            f"cd {client} && env -u FPRIMEPY_DICTIONARY PYTHONPATH={ROOT} {sys.executable} "
            f"-m fprimepy.cli gds --connect 127.0.0.1:{port} --log-dir {client / 'run'} "
            f"2> {tmp_path / 'stderr.txt'}"
        )
        subprocess.run(
            [*tmux, "new-session", "-d", "-s", "gds", "-x", "140", "-y", "40", command],
            check=True,
            timeout=10,
        )

        def capture() -> str:
            return subprocess.run(
                [*tmux, "capture-pane", "-p", "-t", "gds"],
                capture_output=True,
                text=True,
                timeout=10,
            ).stdout

        def keys(*k: str) -> None:
            subprocess.run([*tmux, "send-keys", "-t", "gds", *k], check=True, timeout=10)

        _wait_for(capture, r"rateGroup1\.RgCycles\s+\d+")
        keys("cmdDisp.CMD_NO_OP", "Enter")
        screen = _wait_for(capture, r"cmdDisp\.CMD_NO_OP: OK")
        assert "cmdDisp.NoOpReceived: Received a NO-OP command" in screen
        keys("envManager.SET_ENV ground_c", "Tab")  # enum values from the server's dictionary
        _wait_for(capture, r"cmd> envManager\.SET_ENV ground_casualty")
        keys(" true", "Enter")
        _wait_for(capture, r"envManager\.SET_ENV: OK")
        keys("C-u", "quit", "Enter")
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            alive = subprocess.run(
                [*tmux, "has-session", "-t", "gds"], capture_output=True, timeout=10
            )
            if alive.returncode != 0:
                break
            time.sleep(0.1)
        assert alive.returncode != 0, "the console did not quit"
    finally:
        subprocess.run([*tmux, "kill-server"], capture_output=True, timeout=10)
        server.terminate()
        server.wait(timeout=10)
        if server.stdout is not None:
            server.stdout.close()
    assert (tmp_path / "stderr.txt").read_text() == ""
    commands = (client / "run" / "commands.jsonl").read_text().splitlines()
    assert [(json.loads(c)["command"], json.loads(c)["response"]) for c in commands] == [
        ("cmdDisp.CMD_NO_OP", "OK"),
        ("envManager.SET_ENV", "OK"),
    ]
    assert sorted(p.name for p in client.iterdir()) == ["run"]  # no dictionary file was written


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["gds"], "give a TOPOLOGY to run here, or --connect HOST:PORT"),
        (["gds", str(REF), "--connect", "127.0.0.1:5000"], "not both"),
    ],
)
def test_gds_cli_refuses_bad_options_and_writes_nothing(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    argv: list[str],
    message: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("FPRIMEPY_DICTIONARY", raising=False)
    from fprimepy.cli import main

    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_gds_connect_to_a_peer_without_the_dictionary_exits_two_and_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import socket

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("FPRIMEPY_DICTIONARY", raising=False)
    from fprimepy.cli import main

    with socket.create_server(("127.0.0.1", 0)) as peer:  # accepts (backlog), never answers
        where = f"127.0.0.1:{peer.getsockname()[1]}"
        started = time.monotonic()
        assert main(["gds", "--connect", where]) == 2
        assert time.monotonic() - started < 15
    err = capsys.readouterr().err
    assert err.startswith(f"error: {where} sent no dictionary within 5 s")
    assert "--dictionary FILE" in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


async def test_the_console_app_headless_sends_commands_and_quits(tmp_path: Path) -> None:
    import asyncio

    from prompt_toolkit.application import create_app_session
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from fprimepy import VirtualClock
    from fprimepy.gds.console import ConsoleApp
    from fprimepy.gds.ground import LocalGround
    from fprimepy.gds.runlog import RunLog
    from tests.gds.gdskit import ref_deployment

    dep = ref_deployment(tmp_path, VirtualClock())
    log = RunLog(tmp_path / "log")
    with create_pipe_input() as keyboard, create_app_session(input=keyboard, output=DummyOutput()):
        app = ConsoleApp(LocalGround(dep), log=log)
        async with dep.running():
            task = asyncio.create_task(app.run())

            async def shown(text: str) -> None:
                for _ in range(500):
                    if any(text in t.plain for _, t in app.state.lines):
                        return
                    await asyncio.sleep(0.01)
                raise AssertionError(f"{text!r} not in the event pane")

            keyboard.send_text("counter.Cou\t")
            for _ in range(500):
                if app.input.text == "counter.Counter_Set":
                    break
                await asyncio.sleep(0.01)
            keyboard.send_text(" 5\r")
            await shown("< counter.Counter_Set: OK")
            keyboard.send_text("\x1b[5~")  # PageUp scrolls back
            await asyncio.sleep(0.05)
            assert app.state.scroll > 0
            keyboard.send_text("\x1b[6~filter component counter\r")
            await asyncio.sleep(0.05)
            assert app.state.filter.components == {"counter"}
            keyboard.send_text("quit\r")
            await asyncio.wait_for(task, 5)
    log.close()
    assert app.state.telemetry["counter.Count"].value == 5
    assert "counter.CountSet: Count set to 5" in [
        f"{r.qualified_name}: {r.text}" for r, _ in app.state.lines if r is not None
    ]
    assert (
        '"command": "counter.Counter_Set", "args": [5], "response": "OK"'
        in (tmp_path / "log" / "commands.jsonl").read_text()
    )
