"""Surfaces (a), (b), (c) and (e) of the conformance matrix: a generated mission, played with its
scenario on the built-in simulator, shows the same events whichever way one watches it.

(a) in-process: ``fprimepy run DIR/distributed.yaml --virtual-time --log-dir A``;
(b) a ``--serve`` server and the run log of a ``fprimepy gds --connect`` console (in tmux), which
    gets the dictionary from the server;
(c) NASA's fprime-gds 4.4.1, decoding with the dictionary from ``fprimepy dict``, read back with
    ``fprime-cli events``;
(e) for the two-robot mission, three ``--node`` processes (tests/transport/test_processes.py plays
    the story there; this module checks the story is the in-process one).

The runs are on the virtual clock, so each surface sees the very same run: with ``--wait-ground``
the deployment starts once the ground link is up. Events compare by instance, name and
arguments (fprime-cli shows the formatted text, which carries the arguments), not by time.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from fprimepy.cli import main
from tests.gds.gdskit import free_port, stop_process_group
from tests.missions.conftest import MISSIONS

BIN = Path(sys.executable).parent
ROOT = Path(__file__).resolve().parents[2]
HAVE_GDS = (BIN / "fprime-gds").exists() and (BIN / "fprime-cli").exists()
RUN_TIMEOUT = 180.0
_CLI_EVENT = re.compile(r"^\S+: (\S+) \((\d+)\) \(.*?\) EventSeverity\.(\w+) : (.*)$")
_SERVING = re.compile(r"serving on 127\.0\.0\.1:(\d+)")

Seen = tuple[str, str]  # "instance.NAME", text


def _fprimepy(*args: str) -> list[str]:
    return [sys.executable, "-m", "fprimepy.cli", *args]


def _env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "FPRIMEPY_DICTIONARY"}
    env["PYTHONPATH"] = str(ROOT)
    return env


def run_log(folder: Path) -> list[dict[str, object]]:
    lines = (folder / "events.jsonl").read_text(encoding="utf-8").splitlines()
    return [json.loads(line) for line in lines if line.strip()]


def seen(records: list[dict[str, object]]) -> list[Seen]:
    return [(f"{r['component']}.{r['event']}", str(r["text"])) for r in records]


def with_args(records: list[dict[str, object]]) -> list[tuple[str, str, str]]:
    return [(str(r["component"]), str(r["event"]), json.dumps(r["args"])) for r in records]


@pytest.fixture(scope="module")
def played(
    generated: Callable[[str], Path], tmp_path_factory: pytest.TempPathFactory
) -> Callable[[str], tuple[Path, list[dict[str, object]]]]:
    """``played(name)``: the mission's distributed topology and its in-process run log (a)."""
    cache: dict[str, tuple[Path, list[dict[str, object]]]] = {}

    def get(name: str) -> tuple[Path, list[dict[str, object]]]:
        if name not in cache:
            topology = generated(name) / "distributed.yaml"
            out = tmp_path_factory.mktemp(f"{name}-inprocess")
            done = subprocess.run(
                _fprimepy("run", str(topology), "--virtual-time", "--quiet", "--log-dir", str(out)),
                env=_env(),
                capture_output=True,
                text=True,
                timeout=RUN_TIMEOUT,
            )
            assert done.returncode == 0, done.stdout + done.stderr
            assert "scenario: ended" in done.stdout, done.stdout
            cache[name] = (topology, run_log(out))
        return cache[name]

    return get


@pytest.mark.parametrize("name", sorted(MISSIONS))
def test_a_in_process_run_plays_the_mission(
    name: str, played: Callable[[str], tuple[Path, list[dict[str, object]]]]
) -> None:
    _, records = played(name)
    names = [n for n, _ in seen(records)]
    assert any(n.endswith("Executor.START_RECV") for n in names), names
    assert sum(n.endswith("Executor.SHOW_TRANSITION") for n in names) >= 3
    assert "envManager.ENV_SET" in names  # the scenario was played
    assert not any(n.endswith(".HandlerFault") for n in names), records


@contextlib.contextmanager
def _tmux(name: str) -> Iterator[list[str]]:
    tmux = ["tmux", "-L", f"fprimepy-surfaces-{os.getpid()}-{name}"]
    try:
        yield tmux
    finally:
        subprocess.run([*tmux, "kill-server"], capture_output=True, timeout=10)


@pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")
@pytest.mark.parametrize("name", sorted(MISSIONS))
def test_b_a_connect_clients_run_log_equals_the_in_process_run(
    name: str,
    played: Callable[[str], tuple[Path, list[dict[str, object]]]],
    tmp_path: Path,
) -> None:
    topology, expected = played(name)
    server = subprocess.Popen(
        _fprimepy(
            "run",
            str(topology),
            "--virtual-time",
            "--wait-ground",
            "--quiet",
            "--serve",
            "127.0.0.1:0",
        ),
        env=_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        assert server.stdout is not None
        port = None
        deadline = time.monotonic() + 60
        lines: list[str] = []
        while port is None and time.monotonic() < deadline:
            line = server.stdout.readline().decode()
            if not line:
                break
            lines.append(line)
            m = _SERVING.search(line)
            port = int(m.group(1)) if m else None
        assert port is not None, "".join(lines)
        log = tmp_path / "client"
        with _tmux(name) as tmux:
            command = " ".join(
                [*_fprimepy("gds", "--connect", f"127.0.0.1:{port}", "--log-dir", str(log))]
            )
            subprocess.run(
                [*tmux, "new-session", "-d", "-s", "gds", "-x", "140", "-y", "40", command],
                env=_env(),
                check=True,
                timeout=10,
            )
            rest, _ = server.communicate(timeout=RUN_TIMEOUT)  # the scenario ends the server
            assert server.returncode == 0, "".join(lines) + rest.decode()
            for _ in range(100):  # the console says the link closed, then quits when told
                subprocess.run([*tmux, "send-keys", "-t", "gds", "quit", "Enter"], timeout=10)
                alive = subprocess.run(
                    [*tmux, "has-session", "-t", "gds"], capture_output=True, timeout=10
                )
                if alive.returncode != 0:
                    break
                time.sleep(0.2)
        got = run_log(log)
    finally:
        stop_process_group(server)
    assert with_args(got) == with_args(expected)


def _gds(folder: Path, port: int, dictionary: Path, zmq: list[str]) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [
            str(BIN / "fprime-gds"),
            "-n",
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
            "--dictionary",
            str(dictionary),
            *zmq,
        ],
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )


def cli_events(text: str) -> list[Seen]:
    found = []
    for line in text.splitlines():
        m = _CLI_EVENT.match(line)
        if m:
            found.append((m.group(1), m.group(4)))
    return found


def _through_fprime_gds(
    folder: Path, topology: Path, dictionary: Path, subscribe: float, count: int
) -> str:
    """Run ``topology`` against a fprime-gds of its own and return what ``fprime-cli events``
    printed, once it has printed ``count`` events or 30 s after the run (``subscribe``: the
    seconds fprime-cli is given to subscribe before the run starts)."""
    folder.mkdir()
    zmq = ["--zmq-transport", f"ipc://{folder}/zin", f"ipc://{folder}/zout"]
    port = free_port()
    gds = _gds(folder, port, dictionary, zmq)
    out = (folder / "cli.out").open("w")
    cli: subprocess.Popen[bytes] | None = None
    try:
        time.sleep(3)  # the GDS starts its middleware, comm and plugin processes
        cli = subprocess.Popen(
            [str(BIN / "fprime-cli"), "events", "--dictionary", str(dictionary), *zmq],
            cwd=folder,
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        time.sleep(subscribe)  # fprime-cli subscribes; it has no readiness signal
        done = subprocess.run(
            _fprimepy(
                "run",
                str(topology),
                "--virtual-time",
                "--wait-ground",
                "--quiet",
                "--gds",
                f"127.0.0.1:{port}",
            ),
            env=_env(),
            capture_output=True,
            text=True,
            timeout=RUN_TIMEOUT,
        )
        assert done.returncode == 0, done.stdout + done.stderr
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            out.flush()
            if len(cli_events((folder / "cli.out").read_text())) >= count:
                break
            time.sleep(0.5)
    finally:
        if cli is not None:
            stop_process_group(cli)
        stop_process_group(gds)
        out.close()
    return (folder / "cli.out").read_text()


@pytest.mark.skipif(
    not HAVE_GDS, reason="fprime-gds is not installed (pip install fprime-gds==4.4.1)"
)
@pytest.mark.parametrize("name", sorted(MISSIONS))
def test_c_fprime_gds_decodes_the_same_events(
    name: str,
    played: Callable[[str], tuple[Path, list[dict[str, object]]]],
    tmp_path: Path,
) -> None:
    topology, expected = played(name)
    dictionary = tmp_path / "dict.json"
    assert main(["dict", str(topology), "-o", str(dictionary)]) == 0
    want = seen(expected)
    for attempt, subscribe in enumerate((6.0, 15.0)):
        text = _through_fprime_gds(
            tmp_path / f"try{attempt}", topology, dictionary, subscribe, len(want)
        )
        got = cli_events(text)
        if got == want or want[len(want) - len(got) :] != got:
            break
        # only the first events are missing: fprime-cli, which has no readiness signal, was not
        # subscribed yet when the run began (a loaded machine); once more, waiting longer
    assert got == want, text[-3000:]
    today = time.strftime("%Y-%m-%d")
    transitions = [line for line in text.splitlines() if "Executor.SHOW_TRANSITION" in line]
    assert transitions and all(line.startswith(today) for line in transitions)


def test_e_the_two_robot_story_on_three_nodes_is_the_in_process_one(
    played: Callable[[str], tuple[Path, list[dict[str, object]]]],
) -> None:
    """Three node processes run on the wall clock, and ports between them cross Zenoh, so the
    interleaving of the robots' events differs from the virtual-clock run by design; what must be
    the same is the story, robot by robot. tests/transport/test_processes.py runs the three nodes
    (``test_the_simulated_team_plays_the_demo_story_on_three_nodes``) and checks these milestones
    in the ground node's log; here they are checked on the in-process run of the same mission."""
    _, records = played("rescap-rescar")
    texts = [str(r["text"]) for r in records]
    milestones = [
        "[ResCap] Environment Sensor Updates: ground_casualty = 1",
        "[ResCar] Environment Sensor Updates: find_casualty = 1",
        "[ResCar] any_region: arrived at p",
        "[ResCar] any_region: back at p1.",
        "[ResCap] Environment Sensor Updates: ground_casualty = 0",
    ]
    at = -1
    for milestone in milestones:
        later = [i for i, t in enumerate(texts) if milestone in t and i > at]
        assert later, f"{milestone!r} does not follow in order:\n" + "\n".join(texts)
        at = later[0]
    moves_after = [t for t in texts[at:] if t.startswith("[ResCap] Arrived at")]
    assert moves_after, "ResCap does not patrol again"


def test_the_symbolic_mission_shows_the_numbers_of_the_states_its_strategy_file_describes(
    generated: Callable[[str], Path],
    played: Callable[[str], tuple[Path, list[dict[str, object]]]],
) -> None:
    """ResCap on a symbolic strategy: only the BDD file is written, and every state number the
    executor (on its node) shows decodes, in this process, to the state its text describes."""
    from fprimepy.formats import read_strategy
    from fprimepy.logic import SymbolicAutomaton

    config = generated("rescap-symbolic") / "rescap" / "config"
    assert json.loads((config / "mission.json").read_text())["strategy"] == (
        "config/strategy.bdd.json"
    )
    assert not (config / "strategy.json").exists() and not (config / "strategy.aut").exists()
    strategy = read_strategy(config / "strategy.bdd.json")
    assert isinstance(strategy, SymbolicAutomaton)
    _, records = played("rescap-symbolic")
    shown = [str(r["text"]) for r in records if r["event"] == "SHOW_TRANSITION"]
    assert len(shown) >= 10
    for text in shown:
        number = int(text.split("State #", 1)[1].split(" ", 1)[0])
        state = strategy.state(number)
        assert f"@Region: {strategy.region(number)}(" in text, text
        for action in ("attack", "take_photo"):
            assert f"{action}[{int(state.outputs[action])}]" in text, text
        for sensor in ("enemy", "ground_casualty"):
            assert f"{sensor}[{int(state.inputs[sensor])}]" in text, text
