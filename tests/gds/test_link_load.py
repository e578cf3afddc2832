"""The ground link under load (issue #14): backpressure to TCP, turns between connections,
responses for the asker, bounded output to a peer that does not read, bounded shutdown."""

from __future__ import annotations

import asyncio
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord, VirtualClock
from fprimepy.cli import main
from fprimepy.components.svc import CommandDispatcher
from fprimepy.core.queue import QueueStatistics
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.framing import FprimeFraming
from fprimepy.gds.ground import RemoteGround
from fprimepy.gds.link import GroundLink, PacketStream
from fprimepy.gds.packets import encode_command
from fprimepy.topology import Deployment, load_topology
from tests.gds.gdskit import REF, ROOT, free_port, ref_deployment
from tests.gds.loadparts import Holder

HELD = """\
topology: Held
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x0100, queue_size: 8}
  eventLogger: {class: fprimepy.components.svc.EventLogger,       base_id: 0x0200, queue_size: 256}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore,    base_id: 0x0300}
  timeSource:  {class: fprimepy.components.svc.TimeSource,        base_id: 0x0500}
  holder:      {class: tests.gds.loadparts.Holder,                base_id: 0x2000, queue_size: 2}
patterns:
  command: cmdDisp
  event: eventLogger
  telemetry: tlmStore
  time: timeSource
"""
HOLD = 0x2000
NO_OP = 0x100
COUNTER_SET = 0x1202


def held_topology(tmp_path: Path) -> Path:
    path = tmp_path / "held.yaml"
    path.write_text(HELD, encoding="utf-8")
    return path


async def until(condition: Callable[[], bool], within: float = 10.0) -> None:
    """Poll ``condition`` (real time: the link is real sockets) for at most ``within`` s."""
    deadline = time.monotonic() + within
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"condition not met within {within} s")
        await asyncio.sleep(0.01)


def dispatcher_of(dep: Deployment) -> CommandDispatcher:
    dispatcher = dep["cmdDisp"]
    assert isinstance(dispatcher, CommandDispatcher)
    return dispatcher


def queue_of(dispatcher: CommandDispatcher) -> QueueStatistics:
    statistics = dispatcher.statistics()
    assert statistics is not None
    return statistics


SMALL = 4096


async def open_small(port: int) -> tuple[asyncio.StreamReader, asyncio.StreamWriter]:
    """A connection with a small receive buffer (so a peer that does not read is soon full)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, SMALL)
    sock.setblocking(False)
    await asyncio.get_running_loop().sock_connect(sock, ("127.0.0.1", port))
    return await asyncio.open_connection(sock=sock)


def shrink(peer: PacketStream) -> None:
    """Give the server's side of a connection a small send buffer."""
    sock = peer.writer.transport.get_extra_info("socket")
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, SMALL)


async def test_the_uplink_stops_reading_while_the_dispatcher_cannot_take_commands(
    tmp_path: Path,
) -> None:
    dep = Deployment(load_topology(held_topology(tmp_path)), clock=VirtualClock())
    link = GroundLink(dep)
    dispatcher = dispatcher_of(dep)
    holder = dep["holder"]
    assert isinstance(holder, Holder)
    framing = FprimeFraming()
    # a NO-OP with 2000 bytes of junk arguments: FORMAT_ERROR, once the dispatcher gets to it
    filler = framing.frame(encode_command(NO_OP, bytes(2000)))
    chunk = filler * 64
    async with asyncio.timeout(120):  # a deadlock fails the test instead of hanging it
        async with dep.running():
            await link.serve("127.0.0.1", 0)
            _, writer = await asyncio.open_connection("127.0.0.1", link.port)
            # one HOLD runs, two fill the holder's queue, the next blocks the dispatcher on it
            writer.write(framing.frame(encode_command(HOLD)) * 4)
            await until(lambda: holder.held == 1)
            written, blocked = 0, False
            try:
                while written < 16 * 1024 * 1024 and not blocked:
                    writer.write(chunk)
                    try:
                        await asyncio.wait_for(writer.drain(), 1.0)
                    except TimeoutError:
                        blocked = True  # the server stopped reading: TCP pushes back
                    written += len(chunk)
                assert blocked, f"the server read all {written} bytes"
                assert link.stats.commands <= 4 + 8  # the HOLDs, and what the dispatcher holds
                assert queue_of(dispatcher).depth <= queue_of(dispatcher).capacity
            finally:
                holder.release.set()
            await asyncio.wait_for(writer.drain(), 30)
            sent = 4 + written // len(filler)
            await until(lambda: link.stats.commands == sent and dispatcher.pending_commands == 0)
            writer.close()
            await link.close()
    assert queue_of(dispatcher).high_water <= 8 + 8  # its capacity, and its own messages


async def test_a_command_is_answered_ahead_of_another_connections_flood(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    dispatched: list[int] = []

    def on_event(record: EventRecord) -> None:
        if record.name == "OpCodeDispatched":
            dispatched.append(int(record.args[0]))

    dep.on_event(on_event)
    flood = 20_000
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        _, writer = await asyncio.open_connection("127.0.0.1", link.port)
        writer.write(FprimeFraming().frame(encode_command(NO_OP)) * flood)
        pushing = asyncio.ensure_future(writer.drain())
        await until(lambda: len(dispatched) > 0)
        ground = RemoteGround(link.dictionary)
        await ground.connect("127.0.0.1", link.port)
        assert await ground.command("counter.Counter_Set", ["42"], within=30) is CmdResponse.OK
        ahead = dispatched.index(COUNTER_SET)
        pushing.cancel()
        writer.transport.abort()
        await ground.close()
        await link.close()
    # behind what the flooding connection had in flight and the dispatcher's queue, not behind
    # the whole flood
    assert ahead < 500, f"{ahead} of the flood's commands went first"


async def test_a_response_is_the_askers_own_not_one_for_the_same_opcode(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        _, writer = await asyncio.open_connection("127.0.0.1", link.port)
        # another client's counter.Counter_Set commands without their argument: FORMAT_ERROR
        writer.write(FprimeFraming().frame(encode_command(COUNTER_SET)) * 2000)
        pushing = asyncio.ensure_future(writer.drain())
        await until(lambda: link.stats.commands > 0)
        ground = RemoteGround(link.dictionary)
        await ground.connect("127.0.0.1", link.port)
        for value in ("1", "2", "3"):
            assert await ground.command("counter.Counter_Set", [value]) is CmdResponse.OK
        pushing.cancel()
        writer.transport.abort()
        await ground.close()
        await link.close()


async def test_responses_come_whatever_the_event_filters(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        one, other = RemoteGround(link.dictionary), RemoteGround(link.dictionary)
        await one.connect("127.0.0.1", link.port)
        await other.connect("127.0.0.1", link.port)
        hidden = ["COMMAND", "false"]
        assert await one.command("eventLogger.SET_EVENT_FILTER", hidden) is CmdResponse.OK
        # OpCodeCompleted (severity COMMAND) no longer goes down; the responses still do
        assert await one.command("cmdDisp.CMD_NO_OP", within=5) is CmdResponse.OK
        assert await other.command("counter.Counter_Set", ["5"], within=5) is CmdResponse.OK
        await one.close()
        await other.close()
        await link.close()


async def test_a_peer_that_does_not_read_gets_a_bounded_downlink(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    limit = 64 * 1024
    link = GroundLink(dep, output_limit=limit)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        _, writer = await open_small(link.port)
        await until(lambda: len(link.peers) == 1)
        (peer,) = link.peers
        shrink(peer)
        noop = dispatcher_of(dep).NoOpReceived
        most = 0
        for _ in range(100):
            for _ in range(500):
                noop()  # about 30 bytes each on the link
            await asyncio.sleep(0)
            most = max(most, peer.buffered)
        await until(lambda: peer.dropped > 0)
        # the limit counts packets; once framed (12 bytes more each) they may take more room
        assert most <= 2 * limit
        writer.close()
        await link.close()
    assert link.stats.dropped_packets == peer.dropped


async def test_a_peer_that_lets_its_responses_pile_up_is_disconnected(tmp_path: Path) -> None:
    from fprimepy.gds import cmdlink

    dep = ref_deployment(tmp_path)
    link = GroundLink(dep, output_limit=1024)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        _, writer = await open_small(link.port)
        await until(lambda: len(link.peers) == 1)
        shrink(link.peers[0])
        framing = FprimeFraming()
        tagged = b"".join(framing.frame(cmdlink.encode_command(t, NO_OP)) for t in range(5000))
        writer.write(tagged)  # and never read the answers
        await until(lambda: link.stats.disconnected == 1)
        assert link.peers == []
        writer.close()
        await link.close()


async def test_stopping_refuses_commands_and_bounds_the_drain(tmp_path: Path) -> None:
    dep = Deployment(load_topology(held_topology(tmp_path)), clock=VirtualClock(), drain_within=0.2)
    link = GroundLink(dep, in_flight=64)
    notes: list[str] = []
    link.note = notes.append
    framing = FprimeFraming()
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        _, writer = await asyncio.open_connection("127.0.0.1", link.port)
        # the holder never lets go: the dispatcher stays blocked with its queue full
        writer.write(
            framing.frame(encode_command(HOLD)) * 4 + framing.frame(encode_command(NO_OP)) * 100
        )
        await until(lambda: link.gate.waiting == 1)
        started = time.monotonic()
    stopped_after = time.monotonic() - started
    assert link.gate.closed
    assert dep.dropped_at_stop > 0  # what was still queued when the drain's time was up
    assert stopped_after < 5.0  # the drain is bounded (0.2 s); unbounded, this never ends
    await link.close()
    writer.close()
    assert link.stats.refused > 0
    assert any("not handled" in n for n in notes)


def _rss_mb(pid: int) -> float:
    with open(f"/proc/{pid}/status", encoding="ascii") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


async def _connect_and_command(port: int, dictionary: Dictionary) -> float:
    """Seconds from connecting to the command's response."""
    started = time.monotonic()
    ground = RemoteGround(dictionary)
    await ground.connect("127.0.0.1", port)
    try:
        assert await ground.command("cmdDisp.CMD_NO_OP", within=10) is CmdResponse.OK
    finally:
        await ground.close()
    return time.monotonic() - started


FLOODER = """\
import socket, sys, time
sys.path.insert(0, sys.argv[3])
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.framing import FprimeFraming
from fprimepy.gds.packets import encode_command
chunk = FprimeFraming().frame(encode_command(0x100)) * 4096
s = socket.create_connection(("127.0.0.1", int(sys.argv[1])))
s.settimeout(0.5)
end = time.monotonic() + float(sys.argv[2])
while time.monotonic() < end:  # never reads what the server sends
    try:
        s.sendall(chunk)
    except socket.timeout:
        pass
"""


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads RSS from /proc")
def test_a_flood_on_one_connection_leaves_the_server_bounded_responsive_and_stoppable(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Issue #14: a client streaming CMD_NO_OP for seconds (and never reading) grew the server
    without bound, starved every other client and kept it draining for > 30 s after SIGTERM."""
    port = free_port()
    dictionary = Dictionary.from_topology(load_topology(REF))
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONUNBUFFERED": "1"}
    server = subprocess.Popen(
        [sys.executable, "-m", "fprimepy.cli", "run", str(REF), "--serve", f"127.0.0.1:{port}"],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.DEVNULL,  # every event printed, as a plain `fprimepy run` does
        stderr=subprocess.PIPE,
        text=True,
    )
    flooder: subprocess.Popen[bytes] | None = None
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                assert server.poll() is None and time.monotonic() < deadline
                time.sleep(0.1)
        start_rss = _rss_mb(server.pid)
        flood = 4.0
        flooder = subprocess.Popen(
            [sys.executable, "-c", FLOODER, str(port), str(flood), str(ROOT)], env=env
        )
        peak, began = start_rss, time.monotonic()
        while time.monotonic() - began < flood / 2:
            peak = max(peak, _rss_mb(server.pid))
            time.sleep(0.1)
        answered = asyncio.run(_connect_and_command(port, dictionary))
        # `fprimepy cmd` gets its own command's response (it used to take the flood's)
        code = main(["cmd", "--connect", f"127.0.0.1:{port}", "cmdDisp.CMD_NO_OP_STRING", "mine"])
        assert code == 0 and "cmdDisp.CMD_NO_OP_STRING: OK" in capsys.readouterr().out
        while time.monotonic() - began < flood:
            peak = max(peak, _rss_mb(server.pid))
            time.sleep(0.1)
        assert flooder.poll() is None  # still flooding when the server is told to stop
        server.send_signal(signal.SIGTERM)
        signalled = time.monotonic()
        server.wait(timeout=30)
        stopped = time.monotonic() - signalled
    finally:
        for proc in (flooder, server):
            if proc is not None and proc.poll() is None:
                proc.kill()
                proc.wait(timeout=10)
        if server.stderr is not None:
            server.stderr.close()
    assert server.returncode == 0
    assert peak < 200 and peak - start_rss < 100, (start_rss, peak)
    assert answered < 2.0  # connecting and the command: typically 0.1 s
    assert stopped < 2.0  # typically 0.6 s
