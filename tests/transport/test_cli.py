"""``fprimepy run --node``: the options, their errors, and one node run from the command line."""

from __future__ import annotations

import socket
from pathlib import Path

import pytest

from fprimepy.cli import main
from tests.transport.conftest import PAIR, free_port


@pytest.fixture
def pair_file(tmp_path: Path) -> Path:
    path = tmp_path / "pair.yaml"
    path.write_text(PAIR, encoding="utf-8")
    return path


def test_zenoh_options_without_a_node_are_refused(
    pair_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", str(pair_file), "--zenoh-listen", "127.0.0.1:7447"]) == 2
    assert "the --zenoh-* options need --node NAME" in capsys.readouterr().err


def test_an_unknown_node_is_refused_with_the_nodes_there_are(
    pair_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", str(pair_file), "--node", "bb"]) == 2
    err = capsys.readouterr().err
    assert "no instance of Pair is on node 'bb' (nodes: a, b); did you mean 'b'?" in err


def test_a_bad_endpoint_is_refused(pair_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(pair_file), "--node", "a", "--zenoh-connect", "here"]) == 2
    assert "--zenoh-connect: 'here' is not an endpoint" in capsys.readouterr().err


def test_one_node_runs_alone_and_stops_cleanly(
    pair_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    port = free_port()
    args = ["run", str(pair_file), "--node", "b", "--zenoh-listen", f"127.0.0.1:{port}"]
    assert main([*args, "--zenoh-wait", "0", "--duration", "0.1"]) == 0
    out = capsys.readouterr().out
    assert f"transport: node b (peer) listening on tcp/127.0.0.1:{port}, connecting to -" in out
    assert "transport: starting without node(s) a (not present after 0 s)" in out
    assert "deployment Pair stopped cleanly" in out


def test_a_node_cannot_run_on_virtual_time(
    pair_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["run", str(pair_file), "--node", "a", "--virtual-time"]) == 2
    assert "a virtual clock cannot be shared between processes" in capsys.readouterr().err


def test_a_busy_listen_port_is_a_clear_failure(
    pair_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        args = ["run", str(pair_file), "--node", "b", "--zenoh-listen", f"127.0.0.1:{port}"]
        assert main([*args, "--duration", "0"]) == 1
    err = capsys.readouterr().err
    assert f"node b: cannot open the Zenoh session (listen tcp/127.0.0.1:{port})" in err
    assert "Address already in use" in err
