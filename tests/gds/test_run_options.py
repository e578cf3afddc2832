"""``fprimepy run``'s ground options: bad combinations are refused before anything runs."""

from __future__ import annotations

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
