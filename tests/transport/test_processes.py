"""The ResCap + ResCar mission split over three ``fprimepy run --node`` processes on 127.0.0.1."""

from __future__ import annotations

import asyncio
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fprimepy.core.clock import VirtualClock
from fprimepy.core.fw import EventRecord
from fprimepy.topology import Deployment, load_topology
from fprimepy.transport import CallTimeoutError, NodeConfig, NodeLink, RemoteCallError, plan_node
from tests.transport.conftest import PAIR, free_port
from tests.transport.nodes import NodeProcess, processes
from tests.transport.parts import Client

WATCHED = ("SIGNAL_SENT", "ENV_UPDATE")
LINE = re.compile(r"^\S+ \S+\s+(\w+)\.(\w+): (.*)$")


def _strip(text: str) -> str:
    return re.sub(r" \(region [^)]*\)", "", text)


def by_instance(events: list[tuple[str, str, str]]) -> dict[str, list[str]]:
    result: dict[str, list[str]] = {}
    for instance, name, text in events:
        if name in WATCHED:
            result.setdefault(instance, []).append(f"{name}: {_strip(text)}")
    return result


def in_one_process(topology: Path) -> dict[str, list[str]]:
    seen: list[tuple[str, str, str]] = []

    async def main() -> None:
        dep = Deployment(load_topology(topology), clock=VirtualClock(autojump=True))

        def keep(r: EventRecord) -> None:
            seen.append((r.instance, r.name, r.text))

        dep.on_event(keep)
        async with dep.running():
            await dep.clock.sleep(3.0)
            await dep.command("envManager.SET_ENV", ["ground_casualty", True])
            await dep.clock.sleep(5.0)

    asyncio.run(main())
    return by_instance(seen)


def events_of(node: NodeProcess) -> list[tuple[str, str, str]]:
    return [m.groups() for m in map(LINE.match, node.lines) if m is not None]  # type: ignore[misc]


def start_nodes(
    team: Path, started: list[NodeProcess]
) -> tuple[dict[str, NodeProcess], dict[str, int]]:
    ports = {n: free_port() for n in ("ground", "rescap", "rescar", "serve")}
    nodes = {}
    for name in ("ground", "rescap", "rescar"):
        nodes[name] = node_process(team, name, ports)
        started.append(nodes[name])
    return nodes, ports


def node_process(team: Path, name: str, ports: dict[str, int]) -> NodeProcess:
    args = ["run", team.name, "--node", name, "--zenoh-listen", f"127.0.0.1:{ports[name]}"]
    for other in ("ground", "rescap", "rescar"):
        if other != name:
            args += ["--zenoh-connect", f"127.0.0.1:{ports[other]}"]
    if name == "ground":
        args += ["--serve", f"127.0.0.1:{ports['serve']}", "--log-dir", "ground-logs"]
    else:
        args += ["--quiet"]
    return NodeProcess(args, team.parent)


def command(team: Path, serve_port: int, *words: str) -> None:
    """``fprimepy cmd`` through the ground node's ground link."""
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "fprimepy.cli",
            "cmd",
            "--connect",
            f"127.0.0.1:{serve_port}",
            "--dictionary",
            team.name,
            "--timeout",
            "10",
            *words,
        ],
        cwd=team.parent,
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def robots_running(ground: NodeProcess, times: int = 1) -> None:
    ground.wait_for("resCapExecutor.SHOW_TRANSITION", 40.0, times=times)
    ground.wait_for("resCarExecutor.SHOW_TRANSITION", 40.0, times=times)


@pytest.mark.parametrize("teams", ["team", "symbolic_team"])
def test_mission_across_three_processes_behaves_as_in_one_process(
    teams: str, request: pytest.FixtureRequest
) -> None:
    team: Path = request.getfixturevalue(teams)
    if teams == "symbolic_team":  # each robot's node loads its BDD strategy
        config = sorted(p.name for p in team.parent.glob("*/config/strategy*"))
        assert config == ["strategy.bdd.json", "strategy.bdd.json"], config
    expected = in_one_process(team)
    assert expected["resCarExecutor"][-1] == (
        "ENV_UPDATE: >> [ResCar] Environment Sensor Updates: find_casualty = 0"
    )
    with processes() as started:
        nodes, ports = start_nodes(team, started)
        ground = nodes["ground"]
        ground.wait_for("ground link: serving on")
        robots_running(ground)
        command(team, ports["serve"], "envManager.SET_ENV", "ground_casualty", "True")
        ground.wait_for("[ResCar] Environment Sensor Updates: find_casualty = 0")
        ground.wait_for(
            "resCapExecutor.SHOW_TRANSITION",
            times=ground.count("resCapExecutor.SHOW_TRANSITION") + 1,
        )
        codes = {name: node.stop() for name, node in nodes.items()}
    assert codes == {"ground": 0, "rescap": 0, "rescar": 0}, ground.output
    for node in nodes.values():
        assert "deployment Mission stopped cleanly" in node.output
    assert by_instance(events_of(ground)) == expected
    telemetry = (team.parent / "ground-logs" / "telemetry.jsonl").read_text(encoding="utf-8")
    assert '"channel": "resCapExecutor.CurrentRegion"' in telemetry  # robots' telemetry on ground
    assert '"channel": "resCarExecutor.CurrentState"' in telemetry
    assert "[ground] node rescap is present" in ground.output
    assert "[rescap] node ground is present" in ground.output  # rescap's own event, forwarded


FAST = """\
# the demo's scenario (specs/rescap-rescar/scenario.yaml), quicker: a short take-off, fast vehicles
duration: 300
robots:
  ResCap:
    vehicle: quadrotor
    speed: 120
    altitude: 10
    climb_rate: 20
    avoid: [nofly]
    actions: {attack: {do: descend, altitude: 5}, attack_over: climb, take_photo: photo}
  ResCar:
    vehicle: ground
    speed: 120
    stay_time: 1
    actions: {any_region: {do: fetch, work_time: 0.5}}
timeline:
  - {at: 3, set: {ground_casualty: true}}
"""
ISO = re.compile(r"^(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d+)Z$")


def test_the_simulated_team_plays_the_demo_story_on_three_nodes(tmp_path: Path) -> None:
    """``generate --nodes`` then ``run --node ground|rescap|rescar``: with the built-in simulator on
    each robot's node and the scenario played by the ground node, ResCar drives to ResCap's region
    and back, and ResCap patrols again; the ground node's log shows it all on one clock."""
    from datetime import UTC, datetime

    from fprimepy.cli import main

    began = time.time()
    deadline = time.monotonic() + 55.0
    (tmp_path / "fast.yaml").write_text(FAST, encoding="utf-8")
    team = tmp_path / "team"
    spec = Path(__file__).resolve().parents[2] / "specs" / "rescap-rescar" / "team.yaml"
    argv = ["generate", str(spec), "-d", str(team), "--nodes", "--autostart", "0.5"]
    assert main([*argv, "--scenario", str(tmp_path / "fast.yaml"), "--no-verify"]) == 0
    ports = {n: free_port() for n in ("ground", "rescap", "rescar")}
    with processes() as started:
        nodes = {}
        for name in ("ground", "rescap", "rescar"):
            args = ["run", "distributed.yaml", "--node", name]
            args += ["--zenoh-listen", f"127.0.0.1:{ports[name]}"]
            for other in ports:
                if other != name:
                    args += ["--zenoh-connect", f"127.0.0.1:{ports[other]}"]
            nodes[name] = NodeProcess([*args] if name == "ground" else [*args, "--quiet"], team)
            started.append(nodes[name])
        ground = nodes["ground"]

        def within() -> float:
            return max(0.1, deadline - time.monotonic())

        ground.wait_for("[ResCap] Environment Sensor Updates: ground_casualty = 1", within())
        ground.wait_for("[ResCar] Environment Sensor Updates: find_casualty = 1", within())
        ground.wait_for("[ResCar] any_region: arrived at p", within())
        ground.wait_for("[ResCar] any_region: back at p1.", within())
        released = "[ResCap] Environment Sensor Updates: ground_casualty = 0"
        ground.wait_for(released, within())
        index = next(i for i, line in enumerate(ground.lines) if released in line)
        moves = sum("resCapMove.MOVEFINISHED" in line for line in ground.lines[: index + 1])
        ground.wait_for("resCapMove.MOVEFINISHED", within(), times=moves + 1)  # patrols again
        codes = {name: node.stop() for name, node in nodes.items()}
    assert codes == {"ground": 0, "rescap": 0, "rescar": 0}, ground.output
    assert "simulator: ResCar in the built-in simulator" in nodes["rescar"].output
    assert "simulator: ResCap in the built-in simulator" in nodes["rescap"].output
    assert "times: UTC on node ground's clock" in ground.output
    assert "template action" not in ground.output
    # one clock: every event of every node is stamped with node ground's clock, now
    stamps = [line.split(" ", 1)[0] for line in ground.lines if LINE.match(line)]
    assert any("rescarTransport.PEER_UP" in line for line in ground.lines)
    for stamp in stamps:
        m = ISO.match(stamp)
        assert m is not None, f"{stamp!r} is not on node ground's clock:\n{ground.output}"
        when = datetime.fromisoformat(m.group(1)).replace(tzinfo=UTC).timestamp()
        assert began - 5 < when < time.time() + 5, stamp
    assert (team / "photos").is_dir()  # ResCap's photo of the casualty, taken on its node


def test_a_robot_killed_and_restarted_rejoins_the_mission(team: Path) -> None:
    with processes() as started:
        nodes, ports = start_nodes(team, started)
        ground = nodes["ground"]
        robots_running(ground)
        nodes["rescar"].kill()
        ground.wait_for("groundTransport.PEER_LOST: [ground] node rescar went away")
        ground.wait_for("rescapTransport.PEER_LOST: [rescap] node rescar went away")
        rescar = node_process(team, "rescar", ports)
        started.append(rescar)
        ground.wait_for("groundTransport.PEER_UP: [ground] node rescar is present", times=2)
        ground.wait_for("rescarTransport.PEER_UP: [rescar] node ground is present", times=2)
        ground.wait_for("rescapTransport.PEER_UP: [rescap] node rescar is present", times=2)
        # the restarted robot missed the mission's START: command it through the ground node
        command(team, ports["serve"], "resCarController.START")
        ground.wait_for("[ResCar] Simulation Starts --", times=2)
        ground.wait_for(
            "resCarExecutor.SHOW_TRANSITION",
            times=ground.count("resCarExecutor.SHOW_TRANSITION") + 1,
        )
        command(team, ports["serve"], "envManager.SET_ENV", "ground_casualty", "True")
        ground.wait_for("[ResCar] Environment Sensor Updates: find_casualty = 1")
        ground.wait_for("[ResCap] Environment Sensor Updates: ground_casualty = 0")
        for node in (ground, nodes["rescap"], rescar):
            assert node.stop() == 0, node.output


# node a answers calls (server.echoOut -> helper.echoIn): its calls wait on the loop's thread,
# ready to run calls into it; without that connection, nothing can call into node a, and its calls
# wait inside Zenoh. Both waits give the same results and errors.
CALLING_ONLY = PAIR.replace("  - server.echoOut -> helper.echoIn\n", "")


@pytest.mark.parametrize(("text", "answering"), [(PAIR, 1), (CALLING_ONLY, 0)])
def test_a_sync_call_to_a_frozen_peer_fails_within_its_timeout(
    tmp_path: Path, text: str, answering: int
) -> None:
    path = tmp_path / "pair.yaml"
    path.write_text(text, encoding="utf-8")
    topology = load_topology(path)
    a, b = free_port(), free_port()
    root = Path(__file__).resolve().parents[2]
    args = ["run", str(path), "--node", "b", "--quiet", "--zenoh-listen", f"127.0.0.1:{b}"]
    with processes() as started:
        peer = NodeProcess([*args, "--zenoh-connect", f"127.0.0.1:{a}"], root)
        started.append(peer)

        async def main() -> None:
            plan = plan_node(topology, "a")
            config = NodeConfig(
                "a", listen=(f"tcp/127.0.0.1:{a}",), connect=(f"tcp/127.0.0.1:{b}",), timeout=0.5
            )
            link = NodeLink(topology, plan, config)
            dep = Deployment(topology, instances=plan.instances, connector=link.attach)
            client = dep["client"]
            assert isinstance(client, Client)
            async with link, dep.running():
                assert link.dispatcher is not None
                assert link.dispatcher.answering == answering
                assert await link.wait_for_peers(15.0)
                assert client.addOut(1, 2) == 3
                with pytest.raises(
                    RemoteCallError, match=r"server\.addIn\[0\] on node b: ZeroDivision"
                ):
                    client.addOut(1, 0)
                peer.proc.send_signal(signal.SIGSTOP)  # present, but answers nothing
                try:
                    start = time.monotonic()
                    with pytest.raises(
                        CallTimeoutError,
                        match=r"server\.addIn\[0\] on node b: no reply within 0.5 s",
                    ):
                        client.addOut(1, 2)
                    assert time.monotonic() - start < 1.5
                finally:
                    peer.proc.send_signal(signal.SIGCONT)
                await asyncio.sleep(0.2)
                assert client.addOut(2, 2) == 4  # and it answers again once it runs

        asyncio.run(main())
        assert peer.stop() == 0, peer.output
