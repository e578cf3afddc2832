"""Opt-in authentication of ground clients: with a token, a server takes commands only from the
clients that prove they know it, sends nothing else to the others, and tells them why."""

from __future__ import annotations

import asyncio
import os
import struct
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord
from fprimepy.cli import main
from fprimepy.errors import InputError
from fprimepy.gds import auth, cmdlink
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.framing import FprimeFraming
from fprimepy.gds.ground import RemoteGround
from fprimepy.gds.link import GroundLink
from fprimepy.gds.packets import encode_command
from fprimepy.topology import Deployment, load_topology
from tests.gds.gdskit import REF, ref_deployment

TOKEN = b"5f0c2e8a6b1d4f7e9a3c5b2d8e0f1a4c"


def test_a_proof_holds_only_for_its_token_and_its_nonce() -> None:
    nonce, other = auth.new_nonce(), auth.new_nonce()
    assert len(nonce) == cmdlink.NONCE_SIZE and nonce != other
    mac = auth.proof(TOKEN, nonce)
    assert len(mac) == cmdlink.PROOF_SIZE and TOKEN not in mac
    assert auth.verify(TOKEN, nonce, mac)
    assert not auth.verify(TOKEN, other, mac)  # replayed on another connection
    assert not auth.verify(TOKEN + b"x", nonce, mac)


def test_the_authentication_packets_round_trip_and_malformed_ones_are_errors() -> None:
    nonce = bytes(range(16))
    assert cmdlink.decode(cmdlink.encode_challenge(nonce)) == cmdlink.Challenge(nonce)
    assert cmdlink.decode(cmdlink.encode_proof(bytes(32))) == cmdlink.Proof(bytes(32))
    assert cmdlink.decode(cmdlink.encode_refusal("wrong token")) == cmdlink.Refusal("wrong token")
    with pytest.raises(cmdlink.CommandLinkError, match="malformed"):
        cmdlink.decode(cmdlink.encode_challenge(nonce)[:-1])
    with pytest.raises(ValueError, match="32 bytes"):
        cmdlink.encode_proof(b"short")


def test_a_token_file_holds_one_nonempty_line_of_text(tmp_path: Path) -> None:
    good = tmp_path / "good.token"
    good.write_text(f"  {TOKEN.decode()}\n")
    assert auth.read_token(good) == TOKEN
    cases = {
        "empty.token": (b" \n", "the token file is empty"),
        "two.token": (b"a\nb\n", "a token file holds one line"),
        "binary.token": (b"\xff\xfe", "not UTF-8"),
        "big.token": (b"a" * (auth.MAX_TOKEN_BYTES + 1), "more than the limit of 4096 bytes"),
    }
    for name, (data, message) in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(InputError, match=message) as info:
            auth.read_token(tmp_path / name)
        assert str(tmp_path / name) in str(info.value)
    fifo = tmp_path / "fifo.token"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="not a regular file"):
        auth.read_token(fifo)  # refused at once, not a read that waits for a writer


def test_the_token_file_comes_from_the_option_or_the_environment(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    file = tmp_path / "t"
    file.write_text("from-env\n")
    monkeypatch.delenv(auth.TOKEN_ENV, raising=False)
    assert auth.token_option(None) is None
    monkeypatch.setenv(auth.TOKEN_ENV, str(file))
    assert auth.token_option(None) == b"from-env"
    other = tmp_path / "o"
    other.write_text("given")
    assert auth.token_option(str(other)) == b"given"


async def _serve(tmp_path: Path, **options: object) -> tuple[Deployment, GroundLink]:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep, token=TOKEN, **options)  # type: ignore[arg-type]
    return dep, link


async def _everything_until_closed(reader: asyncio.StreamReader) -> list[bytes]:
    """What the server sends a connection until it closes it (at most 5 s)."""
    framing = FprimeFraming()
    packets: list[bytes] = []
    async with asyncio.timeout(5):
        while data := await reader.read(65536):
            packets += framing.deframe(data)
    return packets


async def test_a_client_with_the_token_gets_the_dictionary_and_its_commands_answered(
    tmp_path: Path,
) -> None:
    dep, link = await _serve(tmp_path)
    events: list[EventRecord] = []
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        ground = RemoteGround(token=TOKEN)
        await ground.connect("127.0.0.1", link.port, dictionary_within=5)
        ground.on_event(events.append)
        assert await ground.command("counter.Counter_Set", ["42"]) is CmdResponse.OK
        await ground.close()
        await link.close()
    assert "counter.CountSet: Count set to 42" in [f"{e.qualified_name}: {e.text}" for e in events]
    assert link.stats.commands == 1 and link.stats.unauthenticated == 0


@pytest.mark.parametrize("with_dictionary", [False, True])
async def test_a_client_without_the_token_is_refused_with_how_to_give_it(
    tmp_path: Path, with_dictionary: bool
) -> None:
    dep, link = await _serve(tmp_path)
    given = Dictionary.from_topology(load_topology(REF)) if with_dictionary else None
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        port = link.port
        ground = RemoteGround(given)
        with pytest.raises(ConnectionError) as info:
            await ground.connect("127.0.0.1", link.port, dictionary_within=5)
        await link.close()
    assert str(info.value) == (
        f"127.0.0.1:{port} asks for a token: give --token-file FILE (or set $FPRIMEPY_TOKEN_FILE)"
    )
    assert link.stats.unauthenticated == 1 and link.stats.commands == 0


async def test_a_wrong_token_is_refused_and_that_client_is_sent_nothing_else(
    tmp_path: Path,
) -> None:
    dep, link = await _serve(tmp_path)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        port = link.port
        good = RemoteGround(token=TOKEN)
        await good.connect("127.0.0.1", link.port, dictionary_within=5)
        reader, writer = await asyncio.open_connection("127.0.0.1", link.port)
        framing = FprimeFraming()
        challenge: list[bytes] = []
        async with asyncio.timeout(5):
            while not challenge:
                challenge = framing.deframe(await reader.read(65536))
        decoded = cmdlink.decode(challenge[0])
        assert isinstance(decoded, cmdlink.Challenge)
        # events flow to the good client meanwhile: none of them reaches this one
        assert await good.command("counter.Counter_Set", ["7"]) is CmdResponse.OK
        writer.write(framing.frame(cmdlink.encode_proof(auth.proof(b"guess", decoded.nonce))))
        rest = await _everything_until_closed(reader)
        writer.close()
        with pytest.raises(ConnectionError) as info:
            await RemoteGround(token=b"guess").connect("127.0.0.1", link.port)
        await good.close()
        await link.close()
    assert [cmdlink.decode(p) for p in rest] == [cmdlink.Refusal("wrong token")]
    assert str(info.value) == f"127.0.0.1:{port} refused the connection: wrong token"
    assert link.stats.unauthenticated == 2 and link.stats.commands == 1


async def test_a_command_sent_before_the_proof_is_not_executed(tmp_path: Path) -> None:
    dep, link = await _serve(tmp_path)
    opcode = Dictionary.from_topology(load_topology(REF)).command("counter.Counter_Set").opcode
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        reader, writer = await asyncio.open_connection("127.0.0.1", link.port)
        framing = FprimeFraming()
        writer.write(framing.frame(encode_command(opcode, struct.pack(">I", 99))))
        packets = await _everything_until_closed(reader)
        writer.close()
        await link.close()
    assert [cmdlink.decode(p) for p in packets][1:] == [
        cmdlink.Refusal("this server takes commands only from clients with its token")
    ]
    assert link.stats.commands == 0
    assert dep.instances["counter"].count != 99  # type: ignore[attr-defined]


async def test_a_connection_that_does_not_prove_in_time_is_closed(tmp_path: Path) -> None:
    dep, link = await _serve(tmp_path, auth_within=0.2)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        reader, writer = await asyncio.open_connection("127.0.0.1", link.port)
        packets = await _everything_until_closed(reader)  # the server closes it: no hang
        writer.close()
        await link.close()
    assert [type(cmdlink.decode(p)) for p in packets] == [cmdlink.Challenge, cmdlink.Refusal]
    assert cmdlink.decode(packets[1]) == cmdlink.Refusal("no proof of the token in time")
    assert link.stats.unauthenticated == 1


async def test_a_client_with_a_token_says_so_when_the_server_asks_for_none(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        with pytest.raises(ConnectionError, match=r"did not ask for the token within 0\.5 s"):
            await RemoteGround(token=TOKEN).connect("127.0.0.1", link.port, within=0.5)
        await link.close()


def test_token_file_is_refused_where_it_means_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    token = tmp_path / "t"
    token.write_text("x\n")
    common = ["--token-file", str(token)]
    assert main(["run", str(REF), "--gds", "127.0.0.1:1", *common, "--duration", "1"]) == 2
    assert capsys.readouterr().err == (
        "error: --token-file is for --serve (a ground system that listens has none)\n"
    )
    assert main(["gds", str(REF), *common, "--log-dir", str(tmp_path / "logs")]) == 2
    assert capsys.readouterr().err == "error: --token-file is for --connect\n"
    assert not (tmp_path / "logs").exists()
