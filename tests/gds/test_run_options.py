"""``fprimepy run``'s ground options: bad combinations are refused before anything runs."""

from __future__ import annotations

import asyncio
import os
import socket
from pathlib import Path

import pytest

from fprimepy.cli import main
from tests.gds.gdskit import REF


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["-a", "127.0.0.1"], "-a/--address needs -p/--port"),
        (["--gds", "127.0.0.1:5000", "--serve", "127.0.0.1:5001"], "choose --gds"),
        (["--gds", "127.0.0.1:port"], "expected HOST:PORT with a numeric port"),
        (["--serve", "127.0.0.1:70000"], "port must be 0 to 65535"),
        (["-p", "0"], "-p/--port must be 1 to 65535, not 0"),
    ],
)
def test_bad_ground_options_exit_two(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    options: list[str],
    message: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(REF), "--virtual-time", "--duration", "1", "--quiet", *options]) == 2
    assert message in capsys.readouterr().err


def test_serving_on_a_port_in_use_is_a_failure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code = main(["run", str(REF), "--duration", "1", "--quiet", "--serve", f"127.0.0.1:{port}"])
    assert code == 1
    assert f"cannot serve on 127.0.0.1:{port}" in capsys.readouterr().err


def test_a_virtual_run_serving_the_link_stops_cleanly(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    assert (
        main(
            [
                "run",
                str(REF),
                "--virtual-time",
                "--duration",
                "2",
                "--quiet",
                "--serve",
                "127.0.0.1:0",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "ground link: serving on 127.0.0.1:" in out
    assert "deployment Ref stopped cleanly" in out


def test_a_run_waiting_for_its_ground_starts_with_the_first_client_and_stops_on_sigterm(
    tmp_path: Path,
) -> None:
    import signal
    import subprocess
    import sys
    import time

    from fprimepy.gds.ground import RemoteGround

    root = Path(__file__).resolve().parents[2]
    proc = subprocess.Popen(
        [
            *(sys.executable, "-m", "fprimepy.cli", "run", str(REF)),
            *("--virtual-time", "--wait-ground", "--serve", "127.0.0.1:0"),
        ],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(root)},
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert "starting when the first client connects" in line, line
        port = int(line.split("127.0.0.1:")[1].split()[0])

        async def first_events() -> list[str]:
            ground = RemoteGround(hold=True)
            names: list[str] = []
            ground.on_event(lambda r: names.append(f"{r.instance}.{r.name}"))
            await ground.connect("127.0.0.1", port)
            ground.release()
            for _ in range(200):
                if names:
                    break
                await asyncio.sleep(0.05)
            await ground.close()
            return names

        names = asyncio.run(first_events())
        assert names[0] == "cmdDisp.OpCodeRegistered"  # the run is seen from its first event
        time.sleep(0.2)
        proc.send_signal(signal.SIGTERM)
        out, _ = proc.communicate(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=5)
    assert proc.returncode == 0, out
    assert "deployment Ref stopped cleanly" in out
