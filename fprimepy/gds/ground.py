"""What a console, a sequence or a script talks to: a deployment in this process, or one across
the ground link.

Both kinds offer the same :class:`Ground` interface: the dictionary, event and telemetry
subscriptions, ``await ground.command(name, values)`` returning the command's response, and the
deployment's time. Over the link the command goes tagged and its response comes back as a packet
for this connection alone, whatever another client sends or an event filter hides
(:mod:`fprimepy.gds.cmdlink`); it follows the command's events on the connection, so they have
been delivered when ``command`` returns. A server that does not offer tagged commands (it does not
answer the Hello sent on connecting) gets plain command packets, and the response is read from
the dispatcher's events as F Prime's ground system does: ``OpCodeCompleted`` (OK),
``OpCodeError`` (its error code) or ``InvalidCommand`` (INVALID_OPCODE), for the oldest
outstanding command with that opcode.

A :class:`RemoteGround` made without a dictionary asks the server for it right after connecting
(:mod:`fprimepy.gds.dictlink`), so ``--connect`` needs no dictionary file. One made with a
``token`` waits for the server's Challenge and proves it knows the token before anything else
(:mod:`fprimepy.gds.auth`); a server that asks for a token the client does not have, or refuses
the one it has, is a :class:`ConnectionError` that says so.
"""

from __future__ import annotations

import asyncio
import collections
import contextlib
import itertools
import random
import time
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any, Protocol

from fprimepy.core.fw import CmdResponse, EventRecord, TlmRecord
from fprimepy.gds import auth, cmdlink
from fprimepy.gds.codec import decode_event, decode_telemetry, encode_args
from fprimepy.gds.dictionary import CommandDef, Dictionary
from fprimepy.gds.dictlink import (
    DICTIONARY_WAIT,
    DictionaryReceiver,
    DictionaryUnavailable,
    is_dictionary_packet,
)
from fprimepy.gds.framing import make_framing
from fprimepy.gds.link import PacketStream
from fprimepy.gds.packets import (
    EventPacket,
    PacketError,
    TelemetryPacket,
    decode_packet,
    encode_command,
)

__all__ = ("WELCOME_WAIT", "Ground", "LocalGround", "RemoteGround", "ResponseTracker")

WELCOME_WAIT = 5.0
"""Seconds (from connecting) a client waits for the server to offer tagged commands."""

EventCallback = Callable[[EventRecord], None]
TlmCallback = Callable[[TlmRecord], None]


class Ground(Protocol):
    """A deployment as the ground sees it."""

    @property
    def dictionary(self) -> Dictionary: ...

    def on_event(self, callback: EventCallback) -> None: ...

    def on_telemetry(self, callback: TlmCallback) -> None: ...

    async def command(self, name: str, values: Sequence[Any] = ()) -> CmdResponse:
        """Send ``name`` with its argument values (text is converted); return its response."""

    async def send_encoded(self, definition: CommandDef, args: bytes) -> CmdResponse:
        """Send a command whose arguments are already serialized; return its response."""

    def now(self) -> float:
        """The deployment's time in seconds (what time tags and absolute sequence times use:
        Unix time on the real clock, the virtual clock's epoch plus its seconds otherwise)."""

    async def sleep(self, seconds: float) -> None:
        """Wait on the deployment's clock."""


class ResponseTracker:
    """Matches the dispatcher's completion events to the commands waiting for them."""

    def __init__(self) -> None:
        self._waiting: dict[int, deque[asyncio.Future[CmdResponse]]] = {}

    @property
    def waiting(self) -> bool:
        """Whether a command waits for its completion event."""
        return any(self._waiting.values())

    def expect(self, opcode: int) -> asyncio.Future[CmdResponse]:
        future: asyncio.Future[CmdResponse] = asyncio.get_running_loop().create_future()
        self._waiting.setdefault(opcode, deque()).append(future)
        return future

    def forget(self, opcode: int, future: asyncio.Future[CmdResponse]) -> None:
        waiting = self._waiting.get(opcode)
        if waiting is not None and future in waiting:
            waiting.remove(future)

    def observe(self, record: EventRecord) -> None:
        if record.name == "OpCodeCompleted" and record.args:
            self._resolve(int(record.args[0]), CmdResponse.OK)
        elif record.name == "OpCodeError" and len(record.args) >= 2:
            self._resolve(int(record.args[0]), CmdResponse(int(record.args[1])))
        elif record.name == "InvalidCommand" and record.args:
            self._resolve(int(record.args[0]), CmdResponse.INVALID_OPCODE)

    def _resolve(self, opcode: int, response: CmdResponse) -> None:
        waiting = self._waiting.get(opcode)
        while waiting:
            future = waiting.popleft()
            if not future.done():
                future.set_result(response)
                return


class LocalGround:
    """A deployment running in this process (``fprimepy gds TOPOLOGY``)."""

    def __init__(self, deployment: Any, dictionary: Dictionary | None = None) -> None:
        self.deployment = deployment
        self.dictionary = dictionary or Dictionary.from_topology(deployment.topology)

    def on_event(self, callback: EventCallback) -> None:
        self.deployment.on_event(callback)

    def on_telemetry(self, callback: TlmCallback) -> None:
        store = self.deployment.pattern_target("telemetry")
        subscribe = getattr(store, "subscribe", None)
        if subscribe is not None:
            subscribe(callback)

    async def command(self, name: str, values: Sequence[Any] = ()) -> CmdResponse:
        definition = self.dictionary.command(name)
        return await self.send_encoded(definition, encode_args(definition, values))

    async def send_encoded(self, definition: CommandDef, args: bytes) -> CmdResponse:
        response: CmdResponse = await self.deployment.command(definition.opcode, args)
        return response

    def now(self) -> float:
        source = self.deployment.pattern_target("time")
        get = getattr(source, "timeGetPort", None)
        if get is not None:
            return float(get(0))
        now: float = self.deployment.clock.workstation_time()
        return now

    async def sleep(self, seconds: float) -> None:
        await self.deployment.clock.sleep(seconds)


class RemoteGround:
    """A deployment across the ground link (``fprimepy run --serve``), F Prime framing.

    Without a ``dictionary``, :meth:`connect` gets the server's.
    """

    #: packets held while the dictionary is on its way or the client is not listening yet
    MAX_BACKLOG = 100_000

    def __init__(
        self,
        dictionary: Dictionary | None = None,
        *,
        framing: str = "fprime",
        hold: bool = False,
        token: bytes | None = None,
    ) -> None:
        self._dictionary = dictionary
        self._token = token
        self._where = "the server"
        self._challenge: asyncio.Future[bytes] | None = None
        self._refusal: ConnectionError | None = None
        """Why the server refused this connection (known once it said so)."""
        # what arrives before the dictionary (or, with ``hold``, before :meth:`release`) waits
        self._backlog: collections.deque[bytes] = collections.deque()
        self._holding = True
        self._hold = hold
        self.dropped = 0
        self._receiver: DictionaryReceiver | None = None
        self._dictionary_ready: asyncio.Future[Dictionary] | None = None
        self.framing_name = framing
        self.tracker = ResponseTracker()
        self._events: list[EventCallback] = []
        self._telemetry: list[TlmCallback] = []
        # whether the server takes tagged commands: known once it welcomes us, or answers
        # something it would have answered after the welcome (the dictionary)
        self._welcome: asyncio.Future[bool] | None = None
        self._welcome_by = 0.0
        self._tags = itertools.count(1)
        self._answers: dict[int, asyncio.Future[CmdResponse]] = {}
        self._stream: PacketStream | None = None
        self._reader_task: asyncio.Task[None] | None = None
        self.bad_packets = 0
        self.closed = asyncio.Event()

    @property
    def dictionary(self) -> Dictionary:
        """The deployment's dictionary (given, or received while connecting)."""
        if self._dictionary is None:
            raise RuntimeError("the dictionary has not been received: connect first")
        return self._dictionary

    async def connect(
        self,
        host: str,
        port: int,
        *,
        within: float = 5.0,
        dictionary_within: float = DICTIONARY_WAIT,
    ) -> None:
        """Connect to a serving deployment; without a dictionary, get the server's.

        Raises:
            ConnectionError: if nothing answers at ``host:port`` within ``within`` seconds, or the
                server refuses the connection (it asks for a token this client lacks, or the
                token is wrong).
            DictionaryUnavailable: if the dictionary is needed and the server has not sent it
                within ``dictionary_within`` seconds (an old server, a fprime-gds-like peer).
        """
        try:
            reader, writer = await asyncio.wait_for(asyncio.open_connection(host, port), within)
        except (TimeoutError, OSError) as exc:
            raise ConnectionError(
                f"cannot connect to {host}:{port}: {exc or 'timed out'}"
            ) from None
        self._where = f"{host}:{port}"
        self._stream = PacketStream(reader, writer, make_framing(self.framing_name, "ground"))
        self._stream.start()
        loop = asyncio.get_running_loop()
        self._welcome = loop.create_future()
        self._challenge = loop.create_future()
        self._reader_task = loop.create_task(self._read())
        if self._token is not None:
            try:
                await self._prove(self._token, within)
            except BaseException:
                await self.close()
                raise
        self._welcome_by = loop.time() + WELCOME_WAIT
        self._stream.send(cmdlink.encode_hello())  # before the dictionary request: answered first
        try:
            if self._dictionary is None:
                await self._fetch_dictionary(f"{host}:{port}", dictionary_within)
            else:  # a refusal shows now, not at the first command
                await self._tagged(loop.time() + WELCOME_WAIT)
        except BaseException:
            await self.close()
            raise
        if not self._hold:
            self.release()

    async def _prove(self, token: bytes, within: float) -> None:
        """Answer the server's Challenge with the proof of ``token``.

        Raises:
            ConnectionError: if no Challenge comes within ``within`` seconds, or the connection
                closes first.
        """
        assert self._stream is not None and self._challenge is not None
        try:
            nonce = await asyncio.wait_for(asyncio.shield(self._challenge), within)
        except TimeoutError:
            raise ConnectionError(
                f"{self._where} did not ask for the token within {within:g} s (is it 'fprimepy run "
                "--serve' with --token-file?)"
            ) from None
        self._stream.send(cmdlink.encode_proof(auth.proof(token, nonce)))

    def _refused(self, reason: str) -> ConnectionError:
        if self._token is None:
            return ConnectionError(
                f"{self._where} asks for a token: give --token-file FILE (or set ${auth.TOKEN_ENV})"
            )
        return ConnectionError(f"{self._where} refused the connection: {reason}")

    def release(self) -> None:
        """Start delivering packets to the listeners, those held since connecting first.

        A ``RemoteGround(hold=True)`` holds them until this is called, so listeners registered
        after :meth:`connect` still see the run from its first event.
        """
        self._holding = False
        while self._backlog:
            self._dispatch(self._backlog.popleft())

    async def _fetch_dictionary(self, where: str, within: float) -> None:
        try:
            await self._fetch_dictionary_from(where, within)
        except DictionaryUnavailable:
            if self._refusal is not None:
                raise self._refusal from None
            raise

    async def _fetch_dictionary_from(self, where: str, within: float) -> None:
        assert self._stream is not None
        receiver = DictionaryReceiver(random.getrandbits(32), where)
        ready: asyncio.Future[Dictionary] = asyncio.get_running_loop().create_future()
        self._receiver, self._dictionary_ready = receiver, ready
        self._stream.send(receiver.request())
        try:
            self._dictionary = await asyncio.wait_for(ready, within)
        except TimeoutError:
            raise receiver.fail(
                f"sent no dictionary within {within:g} s (not a 'fprimepy run --serve'?)"
            ) from None
        finally:
            self._receiver = self._dictionary_ready = None

    async def _read(self) -> None:
        assert self._stream is not None
        try:
            async for packet in self._stream.packets():
                self._downlink(packet)
        finally:
            self.closed.set()
            if self._challenge is not None and not self._challenge.done():
                self._challenge.set_exception(
                    self._refusal or ConnectionError(f"{self._where} closed the connection")
                )
                self._challenge.exception()  # retrieved: nobody may be waiting for it
            welcome = self._welcome
            if self._refusal is not None and welcome is not None and not welcome.done():
                welcome.set_exception(self._refusal)
                welcome.exception()
            self._settle_welcome(False)
            ready, receiver = self._dictionary_ready, self._receiver
            if ready is not None and receiver is not None and not ready.done():
                ready.set_exception(
                    receiver.fail("closed the connection without sending its dictionary")
                )

    def _receive_dictionary(self, packet: bytes) -> None:
        receiver, ready = self._receiver, self._dictionary_ready
        if receiver is None or ready is None or ready.done():
            return
        try:
            dictionary = receiver.feed(packet)
        except DictionaryUnavailable as exc:
            ready.set_exception(exc)
            return
        if dictionary is not None:
            self._settle_welcome(False)  # a server that welcomes does so before this
            ready.set_result(dictionary)

    def _settle_welcome(self, tagged: bool) -> None:
        if self._welcome is not None and not self._welcome.done():
            self._welcome.set_result(tagged)

    def _receive_command_link(self, packet: bytes) -> None:
        try:
            decoded = cmdlink.decode(packet)
        except cmdlink.CommandLinkError:
            self.bad_packets += 1
            return
        if isinstance(decoded, cmdlink.Challenge):
            if self._challenge is not None and not self._challenge.done():
                self._challenge.set_result(decoded.nonce)
        elif isinstance(decoded, cmdlink.Refusal):
            self._refusal = self._refused(decoded.reason)
        elif isinstance(decoded, cmdlink.Welcome):
            self._settle_welcome(True)
        elif isinstance(decoded, cmdlink.TaggedResponse):
            future = self._answers.pop(decoded.tag, None)
            if future is not None and not future.done():
                future.set_result(decoded.response)
        else:
            self.bad_packets += 1

    def _downlink(self, packet: bytes) -> None:
        if is_dictionary_packet(packet):
            self._receive_dictionary(packet)
            return
        if cmdlink.is_command_link_packet(packet):
            self._receive_command_link(packet)
            return
        if self._dictionary is None or self._holding:
            # nothing can be decoded before the dictionary, nor should it be before listeners
            if len(self._backlog) < self.MAX_BACKLOG:
                self._backlog.append(packet)
            else:
                self.dropped += 1
            return
        self._dispatch(packet)

    def _dispatch(self, packet: bytes) -> None:
        dictionary = self.dictionary
        tracking = self.tracker.waiting
        if not (self._events or self._telemetry or tracking):
            return  # nobody listens (``fprimepy cmd`` with tagged commands): nothing to decode
        try:
            decoded = decode_packet(packet)
            if isinstance(decoded, EventPacket):
                if not (self._events or tracking):
                    return
                record = decode_event(dictionary, decoded)
                if tracking:
                    self.tracker.observe(record)
                for callback in self._events:
                    callback(record)
            elif isinstance(decoded, TelemetryPacket):
                if not self._telemetry:
                    return
                for tlm in decode_telemetry(dictionary, decoded):
                    for tcb in self._telemetry:
                        tcb(tlm)
            else:
                self.bad_packets += 1
        except PacketError:
            self.bad_packets += 1

    def on_event(self, callback: EventCallback) -> None:
        self._events.append(callback)

    def on_telemetry(self, callback: TlmCallback) -> None:
        self._telemetry.append(callback)

    def send(self, definition: CommandDef, args: bytes) -> None:
        """Uplink one command without waiting for its response."""
        if self._stream is None:
            raise ConnectionError("not connected")
        self._stream.send(encode_command(definition.opcode, args))

    async def command(
        self, name: str, values: Sequence[Any] = (), *, within: float = 10.0
    ) -> CmdResponse:
        definition = self.dictionary.command(name)
        return await self.send_encoded(definition, encode_args(definition, values), within=within)

    async def send_encoded(
        self, definition: CommandDef, args: bytes, *, within: float = 10.0
    ) -> CmdResponse:
        """Send and wait for the dispatcher's verdict (see the module for how it is matched).

        Raises:
            TimeoutError: if no response arrives within ``within`` seconds.
        """
        loop = asyncio.get_running_loop()
        deadline = loop.time() + within
        if self._stream is None:
            raise ConnectionError("not connected")
        if await self._tagged(deadline):
            tag = next(self._tags) & 0xFFFFFFFF
            answer: asyncio.Future[CmdResponse] = loop.create_future()
            self._answers[tag] = answer
            self._stream.send(cmdlink.encode_command(tag, definition.opcode, args))
            try:
                return await asyncio.wait_for(answer, max(0.0, deadline - loop.time()))
            except TimeoutError:
                self._answers.pop(tag, None)
                raise TimeoutError(f"no response to {definition.name} within {within} s") from None
        future = self.tracker.expect(definition.opcode)
        self.send(definition, args)
        try:
            return await asyncio.wait_for(asyncio.shield(future), max(0.0, deadline - loop.time()))
        except TimeoutError:
            self.tracker.forget(definition.opcode, future)
            raise TimeoutError(f"no response to {definition.name} within {within} s") from None

    async def _tagged(self, deadline: float) -> bool:
        """Whether the server takes tagged commands (waiting for its welcome, at most until
        :data:`WELCOME_WAIT` seconds after connecting or ``deadline``)."""
        welcome = self._welcome
        if welcome is None:
            return False
        if not welcome.done():
            loop = asyncio.get_running_loop()
            wait = min(self._welcome_by, deadline) - loop.time()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(asyncio.shield(welcome), max(0.0, wait))
            if not welcome.done() and loop.time() >= self._welcome_by:
                welcome.set_result(False)  # an older server: plain commands from now on
        return welcome.done() and welcome.result()

    def now(self) -> float:
        return time.time()

    async def sleep(self, seconds: float) -> None:
        await asyncio.sleep(seconds)

    async def close(self) -> None:
        if self._stream is not None:
            await self._stream.close()
        if self._reader_task is not None:
            self._reader_task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._reader_task
