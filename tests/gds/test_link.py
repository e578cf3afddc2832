"""The ground link over loopback TCP: commands up, their events and telemetry down."""

from __future__ import annotations

import asyncio
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord, TlmRecord, VirtualClock
from fprimepy.cli import main
from fprimepy.gds.framing import CcsdsFraming
from fprimepy.gds.ground import RemoteGround
from fprimepy.gds.link import GroundLink
from fprimepy.gds.packets import EventPacket, decode_packet, encode_command
from tests.gds.gdskit import REF, ROOT, ref_deployment


async def test_command_over_the_link_answers_with_its_events_and_telemetry(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    events: list[EventRecord] = []
    tlm: list[TlmRecord] = []
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        ground = RemoteGround(link.dictionary)
        ground.on_event(events.append)
        ground.on_telemetry(tlm.append)
        await ground.connect("127.0.0.1", link.port)
        await link.wait_connected(within=5)
        assert await ground.command("counter.Counter_Set", ["42"]) is CmdResponse.OK
        assert await ground.command("signalGen.SignalGen_Settings", [-1.0, 2.0, "SQUARE"]) is (
            CmdResponse.VALIDATION_ERROR
        )
        assert await ground.command("cmdDisp.CMD_NO_OP_STRING", ["hello world"]) is CmdResponse.OK
        for _ in range(100):
            if any(t.qualified_name == "counter.Count" for t in tlm):
                break
            await asyncio.sleep(0.01)
        await ground.close()
        await link.close()
    texts = [f"{e.qualified_name}: {e.text}" for e in events]
    assert "counter.CountSet: Count set to 42" in texts
    assert "cmdDisp.OpCodeCompleted: Opcode 1202 completed" in texts
    assert "cmdDisp.OpCodeError: Opcode 1011 completed with error VALIDATION_ERROR" in texts
    assert "cmdDisp.NoOpStringReceived: Received a NO-OP string=hello world" in texts
    assert [t.value for t in tlm if t.qualified_name == "counter.Count"] == [42]
    assert link.stats.commands == 3 and link.stats.bad_packets == 0


async def test_events_of_one_virtual_instant_go_down_with_rising_time_tags(tmp_path: Path) -> None:
    """fprime-cli events (following) shows only the first of several equal time tags."""
    clock = VirtualClock()
    dep = ref_deployment(tmp_path, clock)
    link = GroundLink(dep)
    events: list[EventRecord] = []
    async with dep.running():
        await clock.advance(3.0)
        await link.serve("127.0.0.1", 0)
        ground = RemoteGround(link.dictionary)
        ground.on_event(events.append)
        await ground.connect("127.0.0.1", link.port)
        await link.wait_connected(within=5)
        assert await ground.command("counter.Counter_Set", ["42"]) is CmdResponse.OK
        assert await ground.command("cmdDisp.CMD_NO_OP") is CmdResponse.OK
        await ground.close()
        await link.close()
    names = [e.name for e in events]
    assert names == [
        "OpCodeDispatched",
        "CountSet",
        "OpCodeCompleted",
        "OpCodeDispatched",
        "NoOpReceived",
        "OpCodeCompleted",
    ]
    micros = [e.time.seconds * 1_000_000 + e.time.useconds for e in events]
    start = 3_000_000  # all six happened at virtual second 3
    assert micros == [start + k for k in range(6)]


async def test_unknown_opcode_and_garbage_on_the_uplink(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        reader, writer = await asyncio.open_connection("127.0.0.1", link.port)
        await link.wait_connected(within=5)
        from fprimepy.gds.framing import FprimeFraming

        framing = FprimeFraming()
        writer.write(b"sitting well" + framing.frame(encode_command(0x7777)))
        await writer.drain()
        seen: list[bytes] = []
        async with asyncio.timeout(5):
            while not any(p[2:6] == b"\x00\x00\x01\x05" for p in seen):  # InvalidCommand
                seen += framing.deframe(await reader.read(4096))
        writer.close()
        await writer.wait_closed()
        await link.close()
    invalid = next(decode_packet(p) for p in seen if p[2:6] == b"\x00\x00\x01\x05")
    assert isinstance(invalid, EventPacket) and invalid.args == b"\x00\x00\x77\x77"


async def test_ccsds_link_as_a_client_of_a_listening_ground_system(tmp_path: Path) -> None:
    ground_side = CcsdsFraming("ground")
    got: asyncio.Queue[bytes] = asyncio.Queue()

    async def ground_server(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        writer.write(b"sitting well" + ground_side.frame(encode_command(0x100)))
        await writer.drain()
        while data := await reader.read(4096):
            for packet in ground_side.deframe(data):
                await got.put(packet)
        writer.close()

    server = await asyncio.start_server(ground_server, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep, framing="ccsds")
    async with dep.running():
        task = asyncio.create_task(
            link.connect("127.0.0.1", port, retry_interval=0.05, attempts=20)
        )
        names = []
        async with asyncio.timeout(5):
            while "cmdDisp.OpCodeCompleted" not in names:
                packet = decode_packet(await got.get())
                if isinstance(packet, EventPacket):
                    names.append(link.dictionary.event_ids[packet.id].name)
        task.cancel()
        await asyncio.gather(task, return_exceptions=True)
        await link.close()
    server.close()
    await server.wait_closed()
    assert names[:3] == [
        "cmdDisp.OpCodeDispatched",
        "cmdDisp.NoOpReceived",
        "cmdDisp.OpCodeCompleted",
    ]


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def test_cmd_and_seq_cli_against_a_serving_deployment(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    port = _free_port()
    dictionary = tmp_path / "dict.json"
    assert main(["dict", str(REF), "-o", str(dictionary)]) == 0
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
            "30",
        ],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert server.stdout is not None
        line = server.stdout.readline()
        assert f"serving on 127.0.0.1:{port}" in line
        base = ["cmd", "--connect", f"127.0.0.1:{port}", "--dictionary", str(dictionary)]
        assert main([*base, "counter.Counter_Set", "7"]) == 0
        assert main([*base, "signalGen.SignalGen_Settings", "--", "-1", "2", "SINE"]) == 2
        out = capsys.readouterr().out
        assert "counter.Counter_Set: OK" in out and "VALIDATION_ERROR" in out
        assert main([*base, "counter.Counter_St", "7"]) == 2
        assert "did you mean 'counter.Counter_Set'?" in capsys.readouterr().err
        assert main([*base, "counter.Counter_Set", "-3"]) == 2
        assert "greater than or equal to 0" in capsys.readouterr().err
        plan = tmp_path / "plan.seq"
        plan.write_text("R0.1 counter.Counter_Set 3\nR0.1 signalGen.SignalGen_Settings 0 1 SINE\n")
        connect = ["--connect", f"127.0.0.1:{port}", "--dictionary", str(dictionary)]
        assert main(["seq", "run", str(plan), *connect]) == 2  # the second command fails
        lines = capsys.readouterr().out.splitlines()
        assert lines[0].endswith(f"{plan}:1 counter.Counter_Set: OK")
        assert lines[1].endswith(f"{plan}:2 signalGen.SignalGen_Settings: VALIDATION_ERROR")
        assert lines[2] == f"sequence {plan}: stopped (response 2)"
    finally:
        server.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 10
        while server.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        if server.poll() is None:
            server.kill()
        server.wait(timeout=5)
        if server.stdout is not None:
            server.stdout.close()
    assert server.returncode == 0


def test_cmd_cli_without_a_server_is_a_failure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dictionary = tmp_path / "dict.json"
    assert main(["dict", str(REF), "-o", str(dictionary)]) == 0
    port = _free_port()
    code = main(
        [
            "cmd",
            "--connect",
            f"127.0.0.1:{port}",
            "--dictionary",
            str(dictionary),
            "cmdDisp.CMD_NO_OP",
        ]
    )
    assert code == 1
    assert f"cannot connect to 127.0.0.1:{port}" in capsys.readouterr().err
