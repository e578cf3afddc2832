"""The deployment's ground link: F Prime's ground protocol over TCP, as a client or a server.

As a **client** (:meth:`GroundLink.connect`, F Prime's ``Drv.TcpClient``) it connects to a ground
system that listens (fprime-gds is the TCP server); as a **server** (:meth:`GroundLink.serve`) it
accepts ground clients such as ``fprimepy gds --connect``. Either way:

* uplink: bytes are deframed, each command packet ``[desc][opcode][args]`` goes to the deployment's
  command dispatcher (``CommandDispatcher.submit(opcode, args_bytes)``; the target component
  decodes the arguments and answers FORMAT_ERROR when they do not fit);
* downlink: every event the event logger receives and every telemetry update the telemetry store
  receives is serialized with the dictionary's types, framed and written to every connected peer.
  Nothing is dropped: a slow peer's packets wait in its queue (a writer task awaits ``drain``).
  As in F Prime, what happens while no peer is connected is not downlinked. Telemetry goes down as
  it is written (the telemetry store's subscription), not batched on the store's ``Run`` tick.
* time tags are the deployment's (``TB_WORKSTATION_TIME``: Unix time on the real clock, so
  fprime-gds shows today's date; on ``fprimepy run --virtual-time`` the wall-clock time of the start
  plus the virtual seconds). Events, and telemetry, whose tag repeats the previous one go out a
  microsecond apart (:class:`~fprimepy.gds.packets.RisingTimeTags`): ``fprime-cli events`` would
  show only the first of them.

A client that asks for the dictionary (``fprimepy cmd|gds|seq run --connect`` without
``--dictionary``) gets it from the server, on its connection only (:mod:`fprimepy.gds.dictlink`);
a client that does not ask, such as fprime-gds, never sees that exchange.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
from collections.abc import Callable, Coroutine
from typing import Any, Literal, TypeVar

from fprimepy.core.fw import EventRecord, TlmRecord
from fprimepy.errors import RuntimeFault
from fprimepy.gds.codec import event_packet, telemetry_packet
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.dictlink import MAX_REQUESTS, DictionaryServer, is_dictionary_packet
from fprimepy.gds.framing import Framing, make_framing
from fprimepy.gds.packets import CommandPacket, PacketError, RisingTimeTags, decode_packet

__all__ = ("GroundLink", "LinkStatistics", "PacketStream")

T = TypeVar("T")
READ_SIZE = 65536


class LinkStatistics:
    """Counters of a link (shown by ``fprimepy run`` and the benchmark)."""

    __slots__ = ("bad_packets", "commands", "connections", "discarded_bytes", "packets_out")

    def __init__(self) -> None:
        self.commands = 0
        self.packets_out = 0
        self.bad_packets = 0
        self.discarded_bytes = 0
        self.connections = 0


class PacketStream:
    """One TCP peer: frames packets out through a writer task, deframes what comes in."""

    def __init__(
        self,
        reader: asyncio.StreamReader,
        writer: asyncio.StreamWriter,
        framing: Framing,
    ) -> None:
        self.reader, self.writer, self.framing = reader, writer, framing
        self._pending: list[bytes] = []
        self._wake = asyncio.Event()
        self._closed = False
        self._writer_task: asyncio.Task[None] | None = None

    def start(self) -> None:
        self._writer_task = asyncio.get_running_loop().create_task(self._write_loop())

    def send(self, packet: bytes) -> None:
        """Queue one packet (framed and written by the writer task, in order)."""
        if self._closed:
            return
        self._pending.append(packet)
        if len(self._pending) == 1:
            self._wake.set()

    async def _write_loop(self) -> None:
        try:
            while not self._closed or self._pending:
                if not self._pending:
                    self._wake.clear()
                    await self._wake.wait()
                    continue
                batch, self._pending = self._pending, []
                self.writer.write(self.framing.frame_many(batch))
                await self.writer.drain()
        except (ConnectionError, OSError):
            self._closed = True
            self._pending.clear()

    async def packets(self) -> Any:
        """Yield every packet deframed from the peer until it disconnects."""
        while True:
            try:
                data = await self.reader.read(READ_SIZE)
            except (ConnectionError, OSError):
                return
            if not data:
                return
            for packet in self.framing.deframe(data):
                yield packet

    async def close(self, within: float = 2.0) -> None:
        """Write what is queued (for up to ``within`` seconds), then close the connection."""
        self._closed = True
        self._wake.set()
        if self._writer_task is not None:
            with contextlib.suppress(asyncio.TimeoutError, asyncio.CancelledError):
                await asyncio.wait_for(asyncio.shield(self._writer_task), within)
            self._writer_task.cancel()
            with contextlib.suppress(asyncio.CancelledError, ConnectionError, OSError):
                await self._writer_task
        self.writer.close()
        with contextlib.suppress(ConnectionError, OSError, asyncio.TimeoutError):
            await asyncio.wait_for(self.writer.wait_closed(), within)


class GroundLink:
    """Attach a running-to-be :class:`~fprimepy.topology.Deployment` to ground systems."""

    def __init__(
        self,
        deployment: Any,
        *,
        framing: str = "fprime",
        dictionary: Dictionary | None = None,
        note: Callable[[str], None] | None = None,
    ) -> None:
        self.deployment = deployment
        self.note = note or (lambda message: None)
        self.framing_name = framing
        make_framing(framing)  # reject an unknown name now
        self.dictionary = dictionary or Dictionary.from_topology(deployment.topology)
        self.stats = LinkStatistics()
        self._event_tags = RisingTimeTags()
        self._tlm_tags = RisingTimeTags()
        self.dictionary_server = DictionaryServer(self.dictionary)
        self.peers: list[PacketStream] = []
        self._server: asyncio.Server | None = None
        self._connected = asyncio.Event()
        deployment.on_event(self._on_event)
        store = deployment.pattern_target("telemetry")
        subscribe: Callable[[Callable[[TlmRecord], None]], None] | None = getattr(
            store, "subscribe", None
        )
        if subscribe is not None:
            subscribe(self._on_telemetry)

    # ------------------------------------------------------------------ downlink
    def _on_event(self, record: EventRecord) -> None:
        if not self.peers:
            return
        tag = self._event_tags(record.time)
        if tag is not record.time:
            record = dataclasses.replace(record, time=tag)
        try:
            packet = event_packet(self.dictionary, record)
        except (PacketError, ValueError, TypeError):
            self.stats.bad_packets += 1
            return
        self._broadcast(packet)

    def _on_telemetry(self, record: TlmRecord) -> None:
        if not self.peers:
            return
        tag = self._tlm_tags(record.time)
        if tag is not record.time:
            record = dataclasses.replace(record, time=tag)
        try:
            packet = telemetry_packet(self.dictionary, record)
        except (PacketError, ValueError, TypeError):
            self.stats.bad_packets += 1
            return
        self._broadcast(packet)

    def _broadcast(self, packet: bytes) -> None:
        self.stats.packets_out += 1
        for peer in self.peers:
            peer.send(packet)

    # ------------------------------------------------------------------ uplink
    def _uplink(self, packet: bytes) -> None:
        try:
            decoded = decode_packet(packet)
        except PacketError:
            self.stats.bad_packets += 1
            return
        if not isinstance(decoded, CommandPacket):
            self.stats.bad_packets += 1
            return
        dispatcher = self.deployment.pattern_target("command")
        submit = getattr(dispatcher, "submit", None)
        if submit is None:
            self.stats.bad_packets += 1
            return
        self.stats.commands += 1
        submit(decoded.opcode, decoded.args)

    def _answer_dictionary(self, stream: PacketStream, packet: bytes, count: int) -> None:
        """Send the dictionary to the peer that asked (only to it, at most MAX_REQUESTS times)."""
        answer = self.dictionary_server.answer(packet) if count <= MAX_REQUESTS else None
        if answer is None:
            self.stats.bad_packets += 1
            return
        for reply in answer:
            stream.send(reply)

    async def _session(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        stream = PacketStream(reader, writer, make_framing(self.framing_name, "flight"))
        peer = writer.get_extra_info("peername")
        where = f"{peer[0]}:{peer[1]}" if isinstance(peer, tuple) else "peer"
        self.note(f"ground link: {where} connected")
        stream.start()
        self.peers.append(stream)
        self.stats.connections += 1
        self._connected.set()
        requests = 0
        try:
            async for packet in stream.packets():
                if is_dictionary_packet(packet):
                    requests += 1
                    self._answer_dictionary(stream, packet, requests)
                else:
                    self._uplink(packet)
        finally:
            self.peers.remove(stream)
            self.note(f"ground link: {where} disconnected")
            self.stats.discarded_bytes += stream.framing.discarded
            if not self.peers:
                self._connected.clear()
            await stream.close()

    async def _peer_or_stop(self) -> None:
        """Wait for a peer or for the deployment's stop request."""
        peer = asyncio.ensure_future(self._connected.wait())
        stop = asyncio.ensure_future(self.deployment.until_stopped())
        try:
            await asyncio.wait((peer, stop), return_when=asyncio.FIRST_COMPLETED)
        finally:
            for f in (peer, stop):
                f.cancel()
            await asyncio.gather(peer, stop, return_exceptions=True)

    async def wait_connected(self, within: float = 10.0) -> None:
        """Return once a peer is connected.

        Raises:
            TimeoutError: if none connects within ``within`` seconds.
        """
        await asyncio.wait_for(self._connected.wait(), within)

    # ------------------------------------------------------------------ client and server
    async def connect(
        self, host: str, port: int, *, retry_interval: float = 1.0, attempts: int | None = None
    ) -> None:
        """Connect to a ground system (reconnecting after each disconnect) until cancelled.

        ``attempts`` bounds the number of failed connection attempts in a row (``None``: keep
        trying, as F Prime's ``Drv.TcpClient`` does, until the deployment stops).
        """
        failures = 0
        while attempts is None or failures < attempts:
            try:
                reader, writer = await asyncio.wait_for(
                    asyncio.open_connection(host, port), timeout=5.0
                )
            except (TimeoutError, OSError):
                failures += 1
                await asyncio.sleep(retry_interval)
                continue
            failures = 0
            await self._session(reader, writer)
            await asyncio.sleep(retry_interval)
        raise ConnectionError(f"could not connect to {host}:{port} after {attempts} attempts")

    async def serve(self, host: str, port: int) -> asyncio.Server:
        """Listen for ground clients; returns the started server (its port if ``port`` was 0)."""

        async def session(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
            # the server cancels its client tasks when it closes; a client task that ends
            # cancelled makes asyncio's stream callback (Python 3.11) print a traceback
            with contextlib.suppress(asyncio.CancelledError):
                await self._session(reader, writer)

        self._server = await asyncio.start_server(session, host, port)
        return self._server

    @property
    def port(self) -> int:
        """The port the server listens on."""
        if self._server is None or not self._server.sockets:
            raise RuntimeError("the ground link is not serving")
        port: int = self._server.sockets[0].getsockname()[1]
        return port

    async def close(self) -> None:
        if self._server is not None:
            self._server.close()
            await self._server.wait_closed()
            self._server = None
        for peer in list(self.peers):
            await peer.close()

    async def run_with(
        self,
        body: Coroutine[Any, Any, T],
        *,
        mode: Literal["connect", "serve"],
        host: str,
        port: int,
        on_ready: Callable[[GroundLink], None] | None = None,
        wait_for_peer: bool = False,
    ) -> T:
        """Run ``body`` (typically ``deployment.run()``) with the link connecting or serving.

        ``wait_for_peer`` holds ``body`` until a peer is connected (the connection is made, or a
        first client came) or the deployment is asked to stop: a virtual-time deployment has no
        wall-clock moment to keep, and would otherwise run its course before anyone listens.
        """
        task: asyncio.Task[None] | None = None
        if mode == "serve":
            try:
                await self.serve(host, port)
            except OSError as exc:
                body.close()
                raise RuntimeFault(
                    f"cannot serve on {host}:{port}: {exc.strerror or exc}"
                ) from None
        else:
            task = asyncio.get_running_loop().create_task(self.connect(host, port))
        if on_ready is not None:
            on_ready(self)
        try:
            if wait_for_peer:
                await self._peer_or_stop()  # stopped first: the body starts and stops at once
            return await body
        finally:
            if task is not None:
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError, ConnectionError):
                    await task
            await self.close()
