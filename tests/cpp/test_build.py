"""The generated F Prime projects build against the real framework and behave like Python.

Each project is generated and built once per session (see conftest.py); the ResCap binary is then
run on its own (its text logger prints the events) and through fprime-gds 3.5.0, the ground
system of F Prime v3.5, where ``fprime-cli`` decodes its events by name.
"""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from datetime import datetime
from pathlib import Path

import pytest

from fprimepy.fpp import export_topology, fpp_dictionary
from fprimepy.topology import load_topology
from tests.cpp.conftest import Build, FprimeTools

pytestmark = pytest.mark.slow

SHOW = re.compile(r"State #(\d+) === (.*)\.$")
# SET_ENV aimed at these seconds after the deployment starts, mid-way between two transitions (a
# move takes 5 s from the latest change: 9, 14, then 16.5 + 5 = 21.5, 26.5)
ENEMY_AT, CASUALTY_AT, RUN_FOR = 16.5, 24.0, 40.0
# a command that reaches the binary this close to one of its transitions could fall on either side
# of it in the Python run: the run is repeated
CLEARANCE = 0.5


def _names(dictionary: dict[str, list[dict[str, object]]], kind: str, key: str) -> dict[str, int]:
    """``instance.item`` -> id, without the deployment's module prefix; parameter commands by
    fprimepy's names (F Prime calls ``X_PRM_SET`` ``X_PARAM_SET``)."""
    return {
        ".".join(str(e["name"]).split(".")[-2:]).replace("_PARAM_", "_PRM_"): int(str(e[key]))
        for e in dictionary[kind]
    }


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _collapse(seq: list[tuple[int, str]]) -> list[tuple[int, str]]:
    return [x for i, x in enumerate(seq) if i == 0 or seq[i - 1] != x]


def test_user_components_build_as_skeletons_and_keep_their_opcodes(mission_build: Build) -> None:
    assert mission_build.binary.is_file()
    dictionary = json.loads(mission_build.dictionary.read_text(encoding="utf-8"))
    commands = _names(dictionary, "commands", "opcode")
    assert commands["counter.Counter_Set"] == 0x20202
    assert commands["signalGen.SignalGen_Settings"] == 0x20011
    assert commands["cmdDisp.CMD_NO_OP"] == 0x0100  # F Prime's own dispatcher, at fprimepy's id


def test_rescap_mission_has_the_same_ids_and_opcodes_in_both_dictionaries(
    mission_build: Build, rescap_deployment: Path
) -> None:
    cpp = json.loads(mission_build.dictionary.read_text(encoding="utf-8"))
    py = fpp_dictionary(export_topology(load_topology(rescap_deployment / "topology.yaml")))
    services = {"cmdDisp", "eventLogger", "tlmStore", "prmDb", "timeSource", "rateDriver"}
    services |= {"rateGroup1"}
    for kind, key in (
        ("commands", "opcode"),
        ("events", "id"),
        ("telemetryChannels", "id"),
        ("parameters", "id"),
    ):
        ours = {k: v for k, v in _names(py, kind, key).items() if k.split(".")[0] not in services}
        theirs = _names(cpp, kind, key)
        assert ours, kind
        assert {k: theirs.get(k) for k in ours} == ours, kind


def test_rescap_binary_takes_off_and_shows_the_first_transitions_like_python(
    mission_build: Build, rescap_deployment: Path, tmp_path: Path
) -> None:
    run = subprocess.run(
        ["timeout", "-s", "INT", "16", str(mission_build.binary)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
    )
    shown = [
        (int(m.group(1)), m.group(2))
        for line in run.stdout.splitlines()
        if "SHOW_TRANSITION" in line and (m := SHOW.search(line))
    ]
    assert shown[:2] == [
        (
            0,
            "@Sensor: enemy[0] ground_casualty[0]; @Action: attack[0] attack_over[0] "
            "take_photo[0]; @Customs: attack_mode[0]; @Region: p1(left)",
        ),
        (
            1,
            "@Sensor: enemy[0] ground_casualty[0]; @Action: attack[0] attack_over[0] "
            "take_photo[0]; @Customs: attack_mode[0]; @Region: p1(left)",
        ),
    ]
    assert "STARTFINISHED" in run.stdout


@contextmanager
def _gds(tools: FprimeTools, dictionary: Path, folder: Path) -> Iterator[tuple[int, list[str]]]:
    """fprime-gds 3.5.0 on 127.0.0.1 with its own ZeroMQ transport: (its port, the CLI options)."""
    port, tts = _free_port(), _free_port()
    zmq = [f"ipc://{folder}/gds-in", f"ipc://{folder}/gds-out"]
    (folder / "logs").mkdir()
    proc = subprocess.Popen(
        [
            str(tools.bin / "fprime-gds"),
            "-n",
            "-g",
            "none",
            "--dictionary",
            str(dictionary),
            "--ip-address",
            "127.0.0.1",
            "--ip-port",
            str(port),
            "--zmq-transport",
            *zmq,
            "--tts-addr",
            "127.0.0.1",
            "--tts-port",
            str(tts),
            "-l",
            str(folder / "logs"),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        env=tools.env(),
    )
    try:
        time.sleep(5)  # the GDS binds its transport and its server socket
        assert proc.poll() is None, "fprime-gds exited"
        yield port, ["--dictionary", str(dictionary), "--zmq-transport", *zmq]
    finally:
        os.killpg(proc.pid, signal.SIGINT)  # its comm process ignores SIGTERM
        with suppress(subprocess.TimeoutExpired):
            proc.wait(timeout=10)
        time.sleep(1)
        with suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # whatever of its group is left
        proc.wait(timeout=10)


def _cpp_run(tools: FprimeTools, build: Build, folder: Path) -> list[dict[str, str]]:
    """Run the binary through fprime-gds, SET_ENV at fixed times; the events fprime-cli decodes."""
    with _gds(tools, build.dictionary, folder) as (port, cli):
        events_out = (folder / "events.jsonl").open("w")
        events = subprocess.Popen(
            [str(tools.bin / "fprime-cli"), "events", "-j", *cli],
            stdout=events_out,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            env=tools.env(),
        )

        def send(sensor: str) -> subprocess.Popen[bytes]:
            return subprocess.Popen(
                [
                    str(tools.bin / "fprime-cli"),
                    "command-send",
                    "Mission.envManager.SET_ENV",
                    "--arguments",
                    sensor,
                    "true",
                    *cli,
                ],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                env=tools.env(),
            )

        latency = 0.0
        for _ in range(2):  # before the binary is up: how long fprime-cli takes to send (warm)
            sent = time.monotonic()
            assert send("enemy").wait(timeout=60) == 0
            latency = max(latency, time.monotonic() - sent)
        senders: list[subprocess.Popen[bytes]] = []
        app = subprocess.Popen(
            [str(build.binary), "-a", "127.0.0.1", "-p", str(port)],
            cwd=folder,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        began = time.monotonic()
        (folder / "started").write_text(repr(time.time()), encoding="utf-8")
        try:
            for at, sensor in ((ENEMY_AT, "enemy"), (CASUALTY_AT, "ground_casualty")):
                time.sleep(max(0.0, began + at - latency - time.monotonic()))
                # fprime-cli 3.5 command-send now and then loses its command (it exits as soon as
                # it has published it), two sent together as often as one: three, 0.7 s apart (the
                # Python run takes the first that arrived; a repeated SET_ENV changes nothing)
                for copy in range(3):
                    senders.append(send(sensor))
                    if copy < 2:
                        time.sleep(0.7)
            time.sleep(max(0.0, began + RUN_FOR - time.monotonic()))
            for sender in senders:
                sender.wait(timeout=60)
        finally:
            app.send_signal(signal.SIGINT)
            app.wait(timeout=20)
            time.sleep(1)
            os.killpg(events.pid, signal.SIGINT)
            events.wait(timeout=20)
            events_out.close()
    lines = (folder / "events.jsonl").read_text(encoding="utf-8").splitlines()
    return [json.loads(line) for line in lines if line.startswith("{")]


def _python_run(
    deployment: Path, folder: Path, arrived: dict[str, float]
) -> tuple[list[tuple[int, str]], list[float]]:
    """The Python deployment in the simulator, its sensors set at the seconds ``arrived``: the
    states it shows, and the seconds it shows them at (from its first event, at its start)."""
    scenario = folder / "scenario.yaml"
    timeline = "".join(
        f"  - {{at: {at:.2f}, set: {{{sensor}: true}}}}\n" for sensor, at in arrived.items()
    )
    scenario.write_text(f"duration: {RUN_FOR}\ntimeline:\n{timeline}", encoding="utf-8")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "fprimepy.cli",
            "run",
            str(deployment / "topology.yaml"),
            "--scenario",
            str(scenario),
            "--duration",
            str(RUN_FOR),
            "--virtual-time",
        ],
        cwd=deployment,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    states, shown, first = [], [], None
    for line in run.stdout.splitlines():
        stamp = line.split(" ", 1)[0]
        if not stamp.endswith("Z"):
            continue
        at = datetime.fromisoformat(stamp[:-1]).timestamp()
        first = at if first is None else first
        if "resCapExecutor.SHOW_TRANSITION" in line and (m := SHOW.search(line)):
            states.append((int(m.group(1)), m.group(2)))
            shown.append(at - first)
    return states, shown


def test_cpp_and_python_missions_show_the_same_transitions_through_fprime_gds(
    fprime_tools: FprimeTools, mission_build: Build, rescap_deployment: Path, tmp_path: Path
) -> None:
    # the Python run sets each sensor at the second its SET_ENV reached the binary (fprime-cli
    # takes 1 to 4 s to send one on a loaded machine, and now and then loses one); a run where one
    # never arrived, or arrived within CLEARANCE of a transition, is repeated
    problems: list[str] = []
    python: list[tuple[int, str]] = []
    for attempt in range(3):
        run = tmp_path / f"run{attempt}"
        run.mkdir()
        events = _cpp_run(fprime_tools, mission_build, run)
        names = [e["name"] for e in events]
        assert "Mission.resCapExecutor.SHOW_TRANSITION" in names  # decoded by name by fprime-cli
        start = float((run / "started").read_text(encoding="utf-8"))  # the binary's start
        seconds = [datetime.fromisoformat(e["time"]).timestamp() - start for e in events]
        shown = [
            t for e, t in zip(events, seconds, strict=True) if e["name"].endswith("TRANSITION")
        ]
        arrived: dict[str, float] = {}
        problems = []
        for sensor in ("enemy", "ground_casualty"):
            sent = [
                t
                for e, t in zip(events, seconds, strict=True)
                if e["name"].endswith(("ENV_SET", "ENV_UPDATE"))
                and f"{sensor} = " in e["display_text"]
            ]
            if sent:
                arrived[sensor] = min(sent)
            else:
                problems.append(f"{sensor}: never arrived")
        if problems:
            continue
        python, python_shown = _python_run(rescap_deployment, run, arrived)
        for sensor, at in arrived.items():
            near = [round(t, 2) for t in (*shown, *python_shown) if abs(at - t) < CLEARANCE]
            if near:
                problems.append(f"{sensor}: at {at:.2f} s, by transitions at {near} s")
        if not problems:
            break
    assert problems == [], f"no run with both commands clear of the transitions: {problems}"
    cpp = [
        (int(m.group(1)), m.group(2))
        for e in events
        if e["name"].endswith("SHOW_TRANSITION") and (m := SHOW.search(e["display_text"]))
    ]
    assert len(_collapse(python)) >= 4  # take-off, patrol, enemy, casualty
    assert _collapse(cpp) == _collapse(python)
