"""The deployment's ground link: F Prime's ground protocol over TCP, as a client or a server.

As a **client** (:meth:`GroundLink.connect`, F Prime's ``Drv.TcpClient``) it connects to a ground
system that listens (fprime-gds is the TCP server); as a **server** (:meth:`GroundLink.serve`) it
accepts ground clients such as ``fprimepy gds --connect``. Either way:

* uplink: bytes are deframed, each command packet ``[desc][opcode][args]`` goes to the deployment's
  command dispatcher (``CommandDispatcher.submit(opcode, args_bytes)``; the target component
  decodes the arguments and answers FORMAT_ERROR when they do not fit). A connection is read only
  while its next command may go to the dispatcher (:mod:`fprimepy.gds.uplink`): at most
  ``in_flight`` commands of one connection are unanswered at a time, and none is queued while the
  dispatcher's queue is full, so a client sending faster than the deployment commands waits on
  its own TCP window, and the connections take turns. A fprimepy client's tagged commands get
  their response on their own connection (:mod:`fprimepy.gds.cmdlink`); fprime-gds's plain ones
  are answered by the dispatcher's events, as in F Prime;
* downlink: every event the event logger receives and every telemetry update the telemetry store
  receives is serialized with the dictionary's types, framed and written to every connected peer.
  A slow peer's packets wait in its queue (a writer task awaits ``drain``), up to ``output_limit``
  bytes: beyond that its events and telemetry are dropped and counted (a note says so when it
  disconnects), and a peer that lets even its command responses and dictionary pile up past four
  times that is disconnected. As in F Prime, what happens while no peer is connected is not
  downlinked. Telemetry goes down as it is written (the telemetry store's subscription), not
  batched on the store's ``Run`` tick.
* stopping: when the deployment begins to stop the link takes no more commands and stops reading
  (what was received and not dispatched is counted, and noted when the link closes); it keeps
  writing until it is closed, for at most :data:`CLOSE_WITHIN` seconds.
* time tags are the deployment's (``TB_WORKSTATION_TIME``: Unix time on the real clock, so
  fprime-gds shows today's date; on ``fprimepy run --virtual-time`` the wall-clock time of the start
  plus the virtual seconds). Events, and telemetry, whose tag repeats the previous one go out a
  microsecond apart (:class:`~fprimepy.gds.packets.RisingTimeTags`): ``fprime-cli events`` would
  show only the first of them.

A client that asks for the dictionary (``fprimepy cmd|gds|seq run --connect`` without
``--dictionary``) gets it from the server, on its connection only (:mod:`fprimepy.gds.dictlink`);
a client that does not ask, such as fprime-gds, never sees that exchange.

A server made with a ``token`` (``--serve ... --token-file FILE``) serves only the clients that
prove they know it (:mod:`fprimepy.gds.auth`): a new connection gets a Challenge, is sent nothing
else and has nothing it sends acted on until its Proof; a wrong one, another packet first, or none
within :data:`~fprimepy.gds.auth.AUTH_WITHIN` seconds gets a Refusal and is disconnected.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
from collections.abc import Callable, Coroutine
from typing import Any, Literal, TypeVar

from fprimepy.core.fw import CmdResponse, EventRecord, TlmRecord
from fprimepy.errors import RuntimeFault
from fprimepy.gds import auth, cmdlink
from fprimepy.gds.codec import event_packet, telemetry_packet
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.dictlink import MAX_REQUESTS, DictionaryServer, is_dictionary_packet
from fprimepy.gds.framing import Framing, make_framing
from fprimepy.gds.packets import CommandPacket, PacketError, RisingTimeTags, decode_packet
from fprimepy.gds.uplink import GateClosed, Lane, UplinkGate

__all__ = (
    "CLOSE_WITHIN",
    "IN_FLIGHT",
    "OUTPUT_LIMIT",
    "GroundLink",
    "LinkStatistics",
    "PacketStream",
)

T = TypeVar("T")
READ_SIZE = 65536
IN_FLIGHT = 32
"""Commands of one connection dispatched and not yet answered, at most, while it is read."""
OUTPUT_LIMIT = 4 * 1024 * 1024
"""Bytes of packets waiting to be written to one peer beyond which its events and telemetry are
dropped (framing adds its headers to that)."""
CLOSE_WITHIN = 0.25
"""Seconds the link keeps writing what is queued for its peers when it closes."""


class LinkStatistics:
    """Counters of a link (shown by ``fprimepy run`` and the benchmark)."""

    __slots__ = (
        "bad_packets",
        "commands",
        "connections",
        "discarded_bytes",
        "disconnected",
        "dropped_packets",
        "packets_out",
        "refused",
        "unauthenticated",
    )

    def __init__(self) -> None:
        self.commands = 0
        self.packets_out = 0
        self.bad_packets = 0
        self.discarded_bytes = 0
        self.connections = 0
        self.dropped_packets = 0
        """Downlink packets dropped because their peer did not read them."""
        self.disconnected = 0
        """Peers disconnected because they let even essential packets pile up."""
        self.refused = 0
        """Packets received while stopping, and not handled."""
        self.unauthenticated = 0
        """Connections refused for not proving the token."""


class PacketStream:
    """One TCP peer: frames packets out through a writer task, deframes what comes in.

    With a ``limit`` (bytes), :meth:`send` drops a packet when that much is already waiting for
    the peer, and an ``essential`` packet aborts the connection past four times that.
    """

    def __init__(
        self,
        reader: asyncio.StreamReader,
        writer: asyncio.StreamWriter,
        framing: Framing,
        *,
        limit: int | None = None,
    ) -> None:
        self.reader, self.writer, self.framing = reader, writer, framing
        self.limit = limit
        self._pending: list[bytes] = []
        self._pending_bytes = 0
        self._wake = asyncio.Event()
        self._closed = False
        self._writer_task: asyncio.Task[None] | None = None
        self.dropped = 0
        self.aborted = False

    def start(self) -> None:
        self._writer_task = asyncio.get_running_loop().create_task(self._write_loop())

    @property
    def buffered(self) -> int:
        """Bytes waiting to be written to the peer (not yet framed, or in the socket's buffer)."""
        transport = self.writer.transport
        return self._pending_bytes + (transport.get_write_buffer_size() if transport else 0)

    def send(self, packet: bytes, *, essential: bool = False) -> bool:
        """Queue one packet (framed and written by the writer task, in order); ``False`` if it
        was dropped (the stream is closed, or the peer does not read: see the class)."""
        if self._closed:
            return False
        limit = self.limit
        if limit is not None and self.buffered + len(packet) > limit:
            if not essential:
                self.dropped += 1
                return False
            if self.buffered + len(packet) > 4 * limit:
                self.abort()
                return False
        self._pending.append(packet)
        self._pending_bytes += len(packet)
        if len(self._pending) == 1:
            self._wake.set()
        return True

    def abort(self) -> None:
        """Drop what is queued and close the connection now (the peer does not read)."""
        self.aborted = True
        self._closed = True
        self._pending.clear()
        self._pending_bytes = 0
        self._wake.set()
        self.writer.transport.abort()

    async def _write_loop(self) -> None:
        try:
            while not self._closed or self._pending:
                if not self._pending:
                    self._wake.clear()
                    await self._wake.wait()
                    continue
                batch, self._pending = self._pending, []
                self._pending_bytes = 0
                self.writer.write(self.framing.frame_many(batch))
                await self.writer.drain()
        except (ConnectionError, OSError):
            self._closed = True
            self._pending.clear()
            self._pending_bytes = 0

    async def batches(self) -> Any:
        """Yield the packets deframed from each read (a list), until the peer disconnects."""
        while True:
            try:
                data = await self.reader.read(READ_SIZE)
            except (ConnectionError, OSError):
                return
            if not data:
                return
            packets = self.framing.deframe(data)
            if packets:
                yield packets

    async def packets(self) -> Any:
        """Yield every packet deframed from the peer until it disconnects."""
        async for batch in self.batches():
            for packet in batch:
                yield packet

    async def close(self, within: float = 2.0) -> None:
        """Write what is queued for up to ``within`` seconds in all, then close the connection
        (abort it if the peer has not taken everything by then)."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + within
        self._closed = True
        self._wake.set()
        if self._writer_task is not None:
            with contextlib.suppress(asyncio.TimeoutError, asyncio.CancelledError):
                await asyncio.wait_for(asyncio.shield(self._writer_task), within)
            self._writer_task.cancel()
            with contextlib.suppress(asyncio.CancelledError, ConnectionError, OSError):
                await self._writer_task
        self.writer.close()
        try:
            await asyncio.wait_for(self.writer.wait_closed(), max(0.0, deadline - loop.time()))
        except (ConnectionError, OSError):
            pass
        except TimeoutError:
            self.writer.transport.abort()  # the peer does not read what is left


class _Peer:
    """A connected ground client: its stream, its lane at the uplink gate, its dictionary asks."""

    __slots__ = ("lane", "nonce", "requests", "stream", "where")

    def __init__(self, stream: PacketStream, where: str, lane: Lane) -> None:
        self.stream, self.where, self.lane = stream, where, lane
        self.requests = 0
        self.nonce: bytes | None = None
        """The Challenge's nonce while the peer has not proven it knows the token."""


class _Refused(Exception):
    """A connection that did not prove it knows the token (the reason is sent to it)."""


class GroundLink:
    """Attach a running-to-be :class:`~fprimepy.topology.Deployment` to ground systems.

    ``in_flight``: commands of one connection unanswered at once, at most (see the module);
    ``output_limit``: bytes waiting for one peer beyond which its downlink is dropped;
    ``token``: serve only the clients that prove they know it within ``auth_within`` seconds of
    connecting (see the module).
    """

    def __init__(
        self,
        deployment: Any,
        *,
        framing: str = "fprime",
        dictionary: Dictionary | None = None,
        note: Callable[[str], None] | None = None,
        in_flight: int = IN_FLIGHT,
        output_limit: int = OUTPUT_LIMIT,
        token: bytes | None = None,
        auth_within: float = auth.AUTH_WITHIN,
    ) -> None:
        self.deployment = deployment
        self.token, self.auth_within = token, auth_within
        self.note = note or (lambda message: None)
        self.framing_name = framing
        make_framing(framing)  # reject an unknown name now
        self.dictionary = dictionary or Dictionary.from_topology(deployment.topology)
        self.stats = LinkStatistics()
        self._event_tags = RisingTimeTags()
        self._tlm_tags = RisingTimeTags()
        self.dictionary_server = DictionaryServer(self.dictionary)
        self.peers: list[PacketStream] = []
        """The connected peers that are sent the downlink (those that proved the token)."""
        self._unproven: set[PacketStream] = set()
        self._server: asyncio.Server | None = None
        self._connected = asyncio.Event()
        self._closing = asyncio.Event()
        self.output_limit = output_limit
        dispatcher = deployment.pattern_target("command")
        self._submit: Callable[[int, bytes], asyncio.Future[CmdResponse]] | None = getattr(
            dispatcher, "submit", None
        )
        self.gate = UplinkGate(
            in_flight=in_flight,
            room=getattr(dispatcher, "room", None),
            wait_room=getattr(dispatcher, "wait_room", None),
        )
        deployment.on_event(self._on_event)
        on_stopping: Callable[[Callable[[], None]], None] | None = getattr(
            deployment, "on_stopping", None
        )
        if on_stopping is not None:
            on_stopping(self.stop_uplink)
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
    def stop_uplink(self) -> None:
        """Take no more commands (the deployment is stopping); the peers stop being read."""
        self.gate.close()

    def _admit(self, peer: _Peer) -> None:
        """From now on ``peer`` is sent the downlink and may command."""
        self._unproven.discard(peer.stream)
        self.peers.append(peer.stream)
        self._connected.set()

    def _check_proof(self, peer: _Peer, packet: bytes) -> None:
        """Admit ``peer`` if ``packet`` is the Proof for its Challenge.

        Raises:
            _Refused: for anything else.
        """
        assert self.token is not None and peer.nonce is not None
        decoded: object = None
        if cmdlink.is_command_link_packet(packet):
            with contextlib.suppress(cmdlink.CommandLinkError):
                decoded = cmdlink.decode(packet)
        if not isinstance(decoded, cmdlink.Proof):
            raise _Refused("this server takes commands only from clients with its token")
        if not auth.verify(self.token, peer.nonce, decoded.mac):
            raise _Refused("wrong token")
        peer.nonce = None
        self.note(f"ground link: {peer.where} proved the token")
        self._admit(peer)

    async def _receive(self, peer: _Peer, packet: bytes) -> None:
        """Handle one packet from ``peer``: a command (waiting for the gate), or an exchange."""
        if peer.nonce is not None:
            self._check_proof(peer, packet)
            return
        if is_dictionary_packet(packet):
            peer.requests += 1
            self._answer_dictionary(peer.stream, packet, peer.requests)
            return
        if cmdlink.is_command_link_packet(packet):
            try:
                decoded = cmdlink.decode(packet)
            except cmdlink.CommandLinkError:
                self.stats.bad_packets += 1
                return
            if isinstance(decoded, cmdlink.Hello):
                peer.stream.send(cmdlink.encode_welcome(self.gate.bound), essential=True)
            elif isinstance(decoded, cmdlink.TaggedCommand):
                await self._command(peer, decoded.opcode, decoded.args, decoded.tag)
            else:
                self.stats.bad_packets += 1
            return
        try:
            plain = decode_packet(packet)
        except PacketError:
            self.stats.bad_packets += 1
            return
        if not isinstance(plain, CommandPacket):
            self.stats.bad_packets += 1
            return
        await self._command(peer, plain.opcode, plain.args, None)

    async def _command(self, peer: _Peer, opcode: int, args: bytes, tag: int | None) -> None:
        """Queue a command once the gate lets it through; answer a tagged one to its peer."""
        submit = self._submit
        if submit is None:
            self.stats.bad_packets += 1
            return
        gate, lane = self.gate, peer.lane
        if not gate.try_admit(lane):
            await gate.admit(lane)
        self.stats.commands += 1
        try:
            future = submit(opcode, args)
        except BaseException:
            gate.done(lane)
            raise

        def answered(done: asyncio.Future[CmdResponse]) -> None:
            gate.done(lane)
            if tag is not None and not done.cancelled() and done.exception() is None:
                reply = cmdlink.encode_response(tag, opcode, done.result())
                peer.stream.send(reply, essential=True)

        future.add_done_callback(answered)

    def _answer_dictionary(self, stream: PacketStream, packet: bytes, count: int) -> None:
        """Send the dictionary to the peer that asked (only to it, at most MAX_REQUESTS times)."""
        answer = self.dictionary_server.answer(packet) if count <= MAX_REQUESTS else None
        if answer is None:
            self.stats.bad_packets += 1
            return
        for reply in answer:
            stream.send(reply, essential=True)

    async def _session(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        stream = PacketStream(
            reader, writer, make_framing(self.framing_name, "flight"), limit=self.output_limit
        )
        address = writer.get_extra_info("peername")
        where = f"{address[0]}:{address[1]}" if isinstance(address, tuple) else "peer"
        peer = _Peer(stream, where, self.gate.lane())
        self.note(f"ground link: {where} connected")
        stream.start()
        self.stats.connections += 1
        deadline: asyncio.TimerHandle | None = None
        if self.token is None:
            self._admit(peer)
        else:
            peer.nonce = auth.new_nonce()
            self._unproven.add(stream)
            stream.send(cmdlink.encode_challenge(peer.nonce), essential=True)

            def too_late() -> None:
                if peer.nonce is not None:
                    self.stats.unauthenticated += 1
                    self.note(f"ground link: {where} refused: no proof of the token in time")
                    stream.send(cmdlink.encode_refusal("no proof of the token in time"))
                    stream.reader.feed_eof()  # the session ends, writing the refusal as it closes

            deadline = asyncio.get_running_loop().call_later(self.auth_within, too_late)
        try:
            async with contextlib.aclosing(stream.batches()) as batches:
                async for batch in batches:
                    for i, packet in enumerate(batch):
                        try:
                            await self._receive(peer, packet)
                        except GateClosed:
                            self.stats.refused += len(batch) - i
                            raise
        except GateClosed:
            # stopping: read no more, but keep writing to the peer until the link closes
            await self._closing.wait()
        except _Refused as refused:
            self.stats.unauthenticated += 1
            self.note(f"ground link: {where} refused: {refused}")
            stream.send(cmdlink.encode_refusal(str(refused)), essential=True)
        finally:
            if deadline is not None:
                deadline.cancel()
            self._unproven.discard(stream)
            if stream in self.peers:
                self.peers.remove(stream)
            self.stats.discarded_bytes += stream.framing.discarded
            self.stats.dropped_packets += stream.dropped
            dropped = f"; {stream.dropped} downlink packets it did not read were dropped"
            if stream.aborted:
                self.stats.disconnected += 1
                self.note(f"ground link: {where} disconnected: it does not read{dropped}")
            else:
                self.note(f"ground link: {where} disconnected{dropped if stream.dropped else ''}")
            if not self.peers:
                self._connected.clear()
            await stream.close(CLOSE_WITHIN)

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
        """Stop serving, take no more commands, and close every connection (writing what is
        queued for at most :data:`CLOSE_WITHIN` seconds)."""
        self.stop_uplink()
        self._closing.set()
        if self._server is not None:
            self._server.close()
            await self._server.wait_closed()
            self._server = None
        peers = [*self.peers, *self._unproven]
        if peers:
            await asyncio.gather(*(peer.close(CLOSE_WITHIN) for peer in peers))
        if self.stats.refused:
            self.note(
                f"ground link: {self.stats.refused} packets received while stopping were not "
                "handled"
            )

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
