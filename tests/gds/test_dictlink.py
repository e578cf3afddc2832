"""The dictionary over the ground link: a ``--connect`` client without a file gets the server's,
a plain F Prime client never sees the exchange, and a peer that cannot give it is a bounded,
one-line error naming the address."""

from __future__ import annotations

import asyncio
import struct
import time
import zlib
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.dictlink import (
    CHUNK_SIZE,
    DICTIONARY_DESCRIPTOR,
    MAX_CONTENT_SIZE,
    MAX_REQUESTS,
    DictionaryReceiver,
    DictionaryServer,
    DictionaryUnavailable,
    encode_request,
    is_dictionary_packet,
)
from fprimepy.gds.framing import MAX_FPRIME_PAYLOAD, FprimeFraming, make_framing
from fprimepy.gds.ground import RemoteGround
from fprimepy.gds.link import GroundLink
from fprimepy.gds.packets import EventPacket, TelemetryPacket, decode_packet, encode_event
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF, ref_deployment


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


@pytest.mark.parametrize("framing", ["fprime", "ccsds"])
def test_the_transfer_carries_the_json_fprimepy_dict_writes_in_small_packets(
    ref_dict: Dictionary, tmp_path: Path, framing: str
) -> None:
    written = tmp_path / "dict.json"
    ref_dict.write(written)
    answer = DictionaryServer(ref_dict).answer(encode_request(7))
    assert answer is not None and len(answer) > 2  # a start and several data packets
    assert all(len(p) < MAX_FPRIME_PAYLOAD for p in answer)
    assert all(is_dictionary_packet(p) for p in answer)
    flight, ground = make_framing(framing, "flight"), make_framing(framing, "ground")
    receiver = DictionaryReceiver(7, "127.0.0.1:1")
    got = None
    for packet in ground.deframe(flight.frame_many(answer)):
        got = receiver.feed(packet)
    assert got is not None
    assert receiver.text == written.read_text(encoding="utf-8")
    assert (
        got.command("counter.Counter_Set").opcode == ref_dict.command("counter.Counter_Set").opcode
    )
    assert sorted(got.event_ids) == sorted(ref_dict.event_ids)


def test_a_request_is_no_f_prime_packet_and_f_prime_packets_are_no_request() -> None:
    request = encode_request(1)
    assert struct.unpack_from(">H", request)[0] == DICTIONARY_DESCRIPTOR < 0x800  # a CCSDS APID
    assert is_dictionary_packet(request)
    assert not is_dictionary_packet(struct.pack(">HI", DICTIONARY_DESCRIPTOR, 0) + bytes(20))
    from fprimepy import Time

    assert not is_dictionary_packet(encode_event(0x150, Time(1, 0), b"FPYDICT\x01\x00"))


def test_a_corrupt_or_oversized_transfer_is_refused(ref_dict: Dictionary) -> None:
    answer = DictionaryServer(ref_dict).answer(encode_request(3))
    assert answer is not None
    corrupt = [*answer[:-1], answer[-1][:-1] + bytes([answer[-1][-1] ^ 0xFF])]
    receiver = DictionaryReceiver(3, "10.0.0.1:50050")
    with pytest.raises(DictionaryUnavailable, match=r"^10\.0\.0\.1:50050 .*CRC-32.*--dictionary"):
        for packet in corrupt:
            receiver.feed(packet)
    huge = bytearray(answer[0])
    struct.pack_into(">I", huge, len(huge) - 9, MAX_CONTENT_SIZE + 1)
    with pytest.raises(DictionaryUnavailable, match="announced a dictionary of"):
        DictionaryReceiver(3, "h:1").feed(bytes(huge))
    with pytest.raises(DictionaryUnavailable, match="out of order"):
        fresh = DictionaryReceiver(3, "h:1")
        fresh.feed(answer[0])
        fresh.feed(answer[2])
    other = DictionaryReceiver(4, "h:1")  # another transfer's packets are not this one's
    assert all(other.feed(p) is None for p in answer) and other.text is None
    assert [len(p) for p in answer[1:-1]] == [15 + 4 + CHUNK_SIZE] * (len(answer) - 2)
    assert zlib.decompress(b"".join(p[19:] for p in answer[1:])).startswith(b"{")


async def test_a_client_without_a_dictionary_gets_the_servers_and_plain_clients_see_none_of_it(
    tmp_path: Path, ref_dict: Dictionary
) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    events: list[EventRecord] = []
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        plain_reader, plain_writer = await asyncio.open_connection("127.0.0.1", link.port)
        await link.wait_connected(within=5)
        ground = RemoteGround()
        with pytest.raises(RuntimeError, match="connect first"):
            _ = ground.dictionary
        await ground.connect("127.0.0.1", link.port, dictionary_within=5)
        ground.on_event(events.append)
        assert ground.dictionary.command("counter.Counter_Set").opcode == 0x1202
        assert await ground.command("counter.Counter_Set", ["42"]) is CmdResponse.OK
        framing = FprimeFraming()
        completed = struct.pack(">I", ref_dict.events["cmdDisp.OpCodeCompleted"].id)
        seen: list[bytes] = []
        async with asyncio.timeout(5):
            while not any(p[2:6] == completed for p in seen):
                seen += framing.deframe(await plain_reader.read(65536))
        await ground.close()
        plain_writer.close()
        await plain_writer.wait_closed()
        await link.close()
    assert seen and all(isinstance(decode_packet(p), EventPacket | TelemetryPacket) for p in seen)
    assert not any(is_dictionary_packet(p) for p in seen)
    assert framing.discarded == 0
    assert "counter.CountSet: Count set to 42" in [f"{e.qualified_name}: {e.text}" for e in events]
    assert link.stats.bad_packets == 0 and link.stats.commands == 1


async def test_the_dictionary_comes_over_ccsds_framing_too(tmp_path: Path) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep, framing="ccsds")
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        ground = RemoteGround(framing="ccsds")
        await ground.connect("127.0.0.1", link.port, dictionary_within=5)
        assert await ground.command("cmdDisp.CMD_NO_OP") is CmdResponse.OK
        await ground.close()
        await link.close()


async def test_a_server_answers_a_bounded_number_of_requests_per_connection(
    tmp_path: Path,
) -> None:
    dep = ref_deployment(tmp_path)
    link = GroundLink(dep)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        reader, writer = await asyncio.open_connection("127.0.0.1", link.port)
        framing = FprimeFraming()
        writer.write(b"".join(framing.frame(encode_request(n)) for n in range(MAX_REQUESTS + 3)))
        await writer.drain()
        starts: set[int] = set()
        async with asyncio.timeout(5):
            while link.stats.bad_packets < 3 or len(starts) < MAX_REQUESTS:
                for p in framing.deframe(await reader.read(65536)):
                    if is_dictionary_packet(p) and p[10] == 1:  # a start
                        starts.add(struct.unpack_from(">I", p, 11)[0])
        writer.close()
        await writer.wait_closed()
        await link.close()
    assert starts == set(range(MAX_REQUESTS)) and link.stats.bad_packets == 3


async def _old_server(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
    """A peer that speaks F Prime framing but knows nothing of the request: it sends an event and
    answers whatever comes up with fprime-gds's keep-alive."""
    from fprimepy import Time

    framing = FprimeFraming()
    try:
        writer.write(b"sitting well" + framing.frame(encode_event(0x101, Time(1, 0))))
        await writer.drain()
        while await reader.read(4096):
            writer.write(b"sitting well")
            await writer.drain()
    except (ConnectionError, OSError):
        pass
    finally:
        writer.close()


async def test_a_peer_that_never_sends_it_is_a_one_line_error_naming_the_address() -> None:
    server = await asyncio.start_server(_old_server, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    ground = RemoteGround()
    started = time.monotonic()
    with pytest.raises(DictionaryUnavailable) as caught:
        await ground.connect("127.0.0.1", port, dictionary_within=0.3)
    assert time.monotonic() - started < 3
    message = str(caught.value)
    assert message.startswith(f"127.0.0.1:{port} sent no dictionary within 0.3 s")
    assert "--dictionary FILE" in message and "\n" not in message
    server.close()
    await server.wait_closed()


async def test_a_peer_that_hangs_up_is_reported_at_once() -> None:
    async def hang_up(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        writer.close()

    server = await asyncio.start_server(hang_up, "127.0.0.1", 0)
    port = server.sockets[0].getsockname()[1]
    with pytest.raises(DictionaryUnavailable, match=f"127.0.0.1:{port} closed the connection"):
        await RemoteGround().connect("127.0.0.1", port, dictionary_within=30)
    server.close()
    await server.wait_closed()
