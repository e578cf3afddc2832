"""A node's link to the other nodes of a deployment: one Zenoh session, and the proxies that stand in
for ports on other nodes.

Key expressions, under ``fprimepy/<topology>/``:

* ``msg/<instance>/<port>/<index>``: the one-way messages of the connection from that output (async
  inputs; events, telemetry and command registration to the ground node), one publisher each, so
  each connection is ordered; every message carries the sender's epoch and a sequence number;
* ``call/<instance>/<port>/<index>``: the queryable that answers sync and guarded calls on that
  connection;
* ``node/<name>``: the node's liveliness token (its presence).

How each cross-node connection is carried:

============================================  =================================================
target input                                  proxy
============================================  =================================================
async                                         one-way; the receiving port's queue-full policy
                                              applies on arrival, per message; a batch is
                                              queued in one operation
                                              (:meth:`Component.input_bulk_callable`)
sync/guarded of an event, telemetry or        one-way (F Prime's hub forwards these one way)
command-registration pattern
sync/guarded ``TimeGet``                      the local clock's workstation time plus the offset
                                              measured from the time node whenever it
                                              (re)appears (:class:`TimeMirror`)
sync/guarded ``PrmGet``                       request/reply; while the parameter node is away a
                                              read is ``INVALID`` (defaults, with an event)
other sync/guarded                            request/reply with a timeout; an absent node fails
                                              at once with :class:`PeerUnavailableError`, a
                                              silent one with :class:`CallTimeoutError`, a
                                              raising handler with :class:`RemoteCallError`
============================================  =================================================

A sync call blocks its caller's thread (the event loop), as in F Prime; calls coming into the node
meanwhile run nested inside that wait (see :mod:`fprimepy.transport.bridge`), so call chains that
cross nodes and come back do not deadlock. When a node comes back after being away, the local
components register their commands with its dispatcher again.

While a peer node is away, one-way messages to it are held and delivered, in order, when it comes
back (``buffer``, the default, bounded by ``buffer_size``), or counted as dropped (``drop``); either
way an event reports them when the peer returns.
"""

from __future__ import annotations

import asyncio
import enum
import secrets
import struct
import time as _time
import weakref
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from operator import length_hint
from typing import TYPE_CHECKING, Any

from fprimepy.core.component import BulkInput
from fprimepy.core.errors import QueueFullError
from fprimepy.core.fw import CmdReg, Log, ParamValid, PrmGet, Time, TimeGet, Tlm
from fprimepy.topology.build import Connection, Topology
from fprimepy.transport.bridge import LoopDispatcher, StreamBridge
from fprimepy.transport.codec import (
    PortCodec,
    WireError,
    decode_batch,
    decode_batch_header,
    decode_reply,
    decode_request,
    encode_framed_batch,
    encode_reply_error,
    encode_reply_ok,
    encode_request,
)
from fprimepy.transport.config import NodeConfig, OfflinePolicy, zenoh_config
from fprimepy.transport.errors import (
    CallTimeoutError,
    PeerUnavailableError,
    RemoteCallError,
    TransportError,
)
from fprimepy.transport.monitor import MONITOR_BASE_ID, TransportMonitor, monitor_name
from fprimepy.transport.partition import NodePlan, output_name

if TYPE_CHECKING:
    from fprimepy.topology.deployment import Deployment

__all__ = (
    "BATCH",
    "CallProxy",
    "Carriage",
    "LinkStatistics",
    "NodeLink",
    "OneWayProxy",
    "ParamProxy",
    "TimeMirror",
    "carriage",
    "link_of",
    "monitor_connections",
)

_REPLY, _ERROR, _DONE = "reply", "error", "done"
BATCH = 256
"""The most one-way messages of one connection that leave in one publication."""
_ONE_WAY_PATTERN_PORTS = (Log, Tlm, CmdReg)


_links: weakref.WeakKeyDictionary[Any, NodeLink] = weakref.WeakKeyDictionary()


def link_of(deployment: Any) -> NodeLink | None:
    """The link a deployment was built with (``None`` for a single-process deployment)."""
    return _links.get(deployment)


class Carriage(enum.Enum):
    ONE_WAY = "one-way"
    CALL = "call"
    TIME = "time"


def carriage(topology: Topology, c: Connection) -> Carriage:
    """How the transport carries connection ``c`` between nodes."""
    spec = topology.model(c.target).inputs[c.target_port]
    if spec.kind == "async":
        return Carriage.ONE_WAY
    if spec.port_type is TimeGet:
        return Carriage.TIME
    if spec.port_type in _ONE_WAY_PATTERN_PORTS and spec.port_type.__port_returns__ is None:
        return Carriage.ONE_WAY
    return Carriage.CALL


def monitor_connections(topology: Topology, node: str) -> list[Connection]:
    """The connections of ``node``'s :class:`TransportMonitor`: its events and time, like the
    ``event`` and ``time`` patterns give every other instance."""
    result = []
    for kind, port in (("event", "logOut"), ("time", "timeGetOut")):
        for c in topology.connections:
            if c.origin == kind:
                result.append(
                    Connection(monitor_name(node), port, 0, c.target, c.target_port, 0, kind)
                )
                break
    return result


@dataclass(frozen=True)
class LinkStatistics:
    """Counters of a node's link, over every connection."""

    sent: int
    received: int
    held: int
    dropped: int
    rejected_on_arrival: int
    calls: int
    failed_calls: int


def _key(prefix: str, kind: str, c: Connection) -> str:
    return f"{prefix}/{kind}/{c.source}/{c.source_port}/{c.source_index}"


class OneWayProxy:
    """Stands in for a remote input: each call is published (or held while the peer is away).

    Calls made in one turn of the event loop leave together, as one Zenoh publication (at most
    :data:`BATCH` messages), so a burst costs one network message, not one per call. Messages are
    framed (:meth:`PortCodec.encode_framed`) when called, so ``pending`` and ``held`` hold framed
    messages.
    """

    def __init__(
        self,
        link: NodeLink,
        c: Connection,
        codec: PortCodec,
        peer: str,
        policy: OfflinePolicy,
        echo: Callable[[Any], None] | None,
    ) -> None:
        self.link, self.connection, self.codec, self.peer = link, c, codec, peer
        self.name = output_name(c)
        self.policy = policy
        self.key = _key(link.prefix, "msg", c)
        self.echo = echo
        self._pack = codec.framed_packer
        self.publisher: Any = None
        self.online = False  # publisher declared and peer present: see refresh()
        self.seq = 0
        self.sent = 0
        self.pending: list[bytes] = []
        self.held: deque[bytes] = deque()
        self.dropped = 0
        self.dropped_reported = 0
        self.send = self._sender()
        """What the output port calls (the proxy's ``__call__`` calls it too)."""

    def __call__(self, *args: Any) -> None:
        self.send(*args)

    def _sender(self) -> Callable[..., None]:
        """The function behind :attr:`send`: it holds in local variables what stays the same
        from call to call, so that an async port call costs little more than the hand-written
        batching of the transport benchmark's bare Zenoh twin."""
        pack, encode, echo, pending = self._pack, self.codec.encode_framed, self.echo, self.pending
        if pack is not None and echo is None and len(self.codec.names) == 1:
            return self._sender_of_one(pack)

        def send(*args: Any) -> None:
            if echo is not None:
                echo(args[0])
            if pack is None:
                body = encode(args)
            else:
                try:
                    body = pack(*args)
                except struct.error:
                    body = encode(args)  # raises the codec's error
            if not self.online:
                self._away(body)
                return
            pending.append(body)
            count = len(pending)
            if count == 1:
                self._schedule()
            elif count >= BATCH:
                self.send_pending()

        return send

    def _sender_of_one(self, pack: Callable[[Any], bytes]) -> Callable[[Any], None]:
        """:meth:`_sender` for a port of one plain-number argument (the common case): it takes
        exactly one argument (another number of them is a ``TypeError`` that names the output,
        ``source.dataOut[0]() takes 1 positional argument but 2 were given``), makes no tuple of
        arguments and packs in one C call."""
        encode, pending = self.codec.encode_framed, self.pending

        def send(value: Any, /) -> None:
            try:
                body = pack(value)
            except struct.error:
                body = encode((value,))  # raises the codec's error
            if not self.online:
                self._away(body)
                return
            pending.append(body)
            count = len(pending)
            if count == 1:
                self._schedule()
            elif count >= BATCH:
                self.send_pending()

        send.__name__ = send.__qualname__ = self.name
        return send

    def refresh(self) -> None:
        """Bring :attr:`online` up to date: the link calls this whenever the publisher or the
        peer's presence changes, so that a call checks one attribute."""
        self.online = self.publisher is not None and self.link.present.get(self.peer, False)

    def _away(self, body: bytes) -> None:
        self.send_pending()  # holds (or drops) what is pending, so the order stays
        self._offline(body)

    def _schedule(self) -> None:
        """The first message of this turn: the batch leaves at the end of the turn."""
        loop = self.link.loop
        if loop is None:
            self.send_pending()
        else:
            loop.call_soon(self.send_pending)

    def send_pending(self) -> None:
        """Publish the messages of this turn, or hold or drop them while the peer is away."""
        pending = self.pending  # the same list always: the senders hold it
        if not pending:
            return
        bodies = pending.copy()
        pending.clear()
        if self.online:
            self._put(bodies)
            return
        for body in bodies:
            self._offline(body)

    def _offline(self, body: bytes) -> None:
        if self.policy == "buffer" and len(self.held) < self.link.buffer_size:
            self.held.append(body)
        else:
            self.dropped += 1

    def _put(self, bodies: list[bytes]) -> None:
        first = self.seq + 1
        self.seq += len(bodies)
        self.publisher.put(encode_framed_batch(self.link.epoch, first, bodies))
        self.sent += len(bodies)

    def flush(self) -> int:
        """Publish what was held (the peer is back), in order; returns how many."""
        count = 0
        while self.held and self.publisher is not None:
            bodies = [self.held.popleft() for _ in range(min(BATCH, len(self.held)))]
            self._put(bodies)
            count += len(bodies)
        return count


class CallProxy:
    """Stands in for a remote sync or guarded input: a request/reply with a timeout."""

    def __init__(self, link: NodeLink, c: Connection, codec: PortCodec, peer: str) -> None:
        self.link, self.connection, self.codec, self.peer = link, c, codec, peer
        self.target = f"{c.target}.{c.target_port}[{c.target_index}]"
        self.key = _key(link.prefix, "call", c)
        self.querier: Any = None
        self.calls = 0
        self.failed = 0

    def _fail(self, exc: Exception) -> Exception:
        self.failed += 1
        return exc

    def _wait_on_loop(
        self, dispatcher: LoopDispatcher, payload: bytes, within: float
    ) -> tuple[str, Any] | None:
        """The call's outcome, handed over by a reply callback to the loop's thread, which runs
        the calls coming into this loop meanwhile (:meth:`LoopDispatcher.wait`); ``None`` when
        nothing came ``within`` seconds."""
        import zenoh

        def start(put: Callable[[tuple[str, Any]], None]) -> None:
            def on_reply(reply: Any) -> None:
                if reply.ok is not None:
                    put((_REPLY, reply.ok.payload.to_bytes()))
                else:
                    put((_ERROR, reply.err.payload.to_string()))

            def on_done() -> None:
                put((_DONE, None))

            self.querier.get(
                zenoh.handlers.Callback(on_reply, on_done, indirect=False), payload=payload
            )

        return dispatcher.wait(start, within)

    def _wait_in_zenoh(self, payload: bytes) -> tuple[str, Any]:
        """The call's outcome, waited for in Zenoh's reply channel, whose receive releases the GIL
        and wakes on the reply: a thread switch fewer than :meth:`_wait_on_loop`. Only for a loop
        that answers no calls (``LoopDispatcher.answering`` is 0), since nothing else runs
        meanwhile. Zenoh ends the query after the querier's timeout (a ``Timeout`` error
        reply)."""
        for reply in self.querier.get(payload=payload):
            if reply.ok is not None:
                return _REPLY, reply.ok.payload.to_bytes()
            return _ERROR, reply.err.payload.to_string()
        return _DONE, None

    def __call__(self, *args: Any) -> Any:
        link = self.link
        timeout = link.config.timeout
        self.calls += 1
        if self.querier is None or not link.present.get(self.peer, False):
            raise self._fail(
                PeerUnavailableError(
                    f"{self.target} is on node {self.peer}, which is not reachable "
                    f"(called from {output_name(self.connection)})"
                )
            )
        payload = encode_request(self.codec.encode_args(args))
        dispatcher = link.dispatcher
        outcome: tuple[str, Any] | None = None
        if dispatcher is not None:
            if dispatcher.answering:
                outcome = self._wait_on_loop(dispatcher, payload, timeout + 0.5)
            else:
                outcome = self._wait_in_zenoh(payload)
        if outcome is None or (outcome[0] == _ERROR and outcome[1] == "Timeout"):
            raise self._fail(
                CallTimeoutError(
                    f"{self.target} on node {self.peer}: no reply within {timeout:g} s"
                )
            )
        kind, value = outcome
        if kind == _DONE:
            raise self._fail(
                PeerUnavailableError(f"{self.target} on node {self.peer}: nothing answered")
            )
        if kind == _ERROR:
            raise self._fail(RemoteCallError(f"{self.target} on node {self.peer}: {value}"))
        try:
            ok, body = decode_reply(value)
        except WireError as exc:
            raise self._fail(RemoteCallError(f"{self.target}: bad reply: {exc}")) from None
        if isinstance(body, str) or not ok:
            raise self._fail(RemoteCallError(f"{self.target} on node {self.peer}: {body!s}"))
        if self.codec.returns is None:
            return None
        return self.codec.decode_result(body)


class ParamProxy(CallProxy):
    """A remote parameter database: while its node is unreachable a read is ``INVALID``, so the
    component starts on its defaults (an event says so) instead of failing to start."""

    def __call__(self, *args: Any) -> Any:
        try:
            return super().__call__(*args)
        except TransportError as exc:
            monitor = self.link.monitor
            if monitor is not None:
                monitor.PARAM_DEFAULTS(self.link.node, output_name(self.connection), str(exc)[:200])
            return (ParamValid.INVALID, b"")


class TimeMirror:
    """Stands in for a remote time source: the local clock plus the offset measured from it.

    Time tags are workstation time (Unix seconds, :meth:`~fprimepy.core.clock.Clock.workstation_time`)
    on every node, so before the first measurement the local clock already agrees with the time
    node's on one machine; the offset corrects the difference between machines. Every event of a
    deployment, whichever node emits it, is thus stamped on the time node's clock: a node's log has
    one clock.
    """

    def __init__(self, link: NodeLink, c: Connection, peer: str) -> None:
        self.link, self.connection, self.peer = link, c, peer
        self.key = _key(link.prefix, "call", c)
        self.offset = 0.0
        self.base = 2
        self.synced = False
        self.querier: Any = None

    def __call__(self) -> Time:
        return Time.from_float(self._now() + self.offset, base=self.base)

    def _now(self) -> float:
        dep = self.link.deployment
        return dep.clock.workstation_time() if dep is not None else 0.0

    def sync(self) -> None:
        """Ask the time node once (without blocking) and keep the offset."""
        import zenoh

        if self.querier is None:
            return
        loop = self.link.loop
        sent = self._now()
        payload = encode_request(b"")

        def on_reply(reply: Any) -> None:  # a Zenoh thread
            if reply.ok is None or loop is None:
                return
            data = reply.ok.payload.to_bytes()
            try:
                loop.call_soon_threadsafe(self._set, sent, data)
            except RuntimeError:
                return

        self.querier.get(zenoh.handlers.Callback(on_reply, indirect=False), payload=payload)

    def _set(self, sent: float, data: bytes) -> None:
        try:
            ok, body = decode_reply(data)
            if not ok or not isinstance(body, bytes):
                return
            remote: Time = PortCodec(TimeGet).decode_result(body)
        except WireError:
            return
        received = self._now()
        offset = float(remote) - (sent + received) / 2
        # within the measurement's uncertainty (half the round trip) the clocks agree (one
        # machine): keep the local clock rather than a delay's noise
        self.offset = offset if abs(offset) > (received - sent) / 2 else 0.0
        self.base = remote.base
        self.synced = True


class NodeLink:
    """One node's Zenoh session, its presence, and the proxies of its cross-node connections.

    Build it, pass :meth:`attach` as the ``connector`` of the node's
    :class:`~fprimepy.topology.deployment.Deployment` (with ``instances=plan.instances``), then run
    the deployment inside ``async with link.opened():``.
    """

    def __init__(
        self,
        topology: Topology,
        plan: NodePlan,
        config: NodeConfig,
        *,
        offline: Mapping[str, OfflinePolicy] | None = None,
        buffer_size: int = 10_000,
        on_status: Callable[[str], None] | None = None,
    ) -> None:
        self.topology = topology
        self.plan = plan
        self.config = config
        self.node = plan.node
        self.prefix = f"fprimepy/{topology.name}"
        self.offline = dict(offline or {})
        self.buffer_size = buffer_size
        self.epoch = secrets.randbits(63)
        self.present: dict[str, bool] = {}
        self.deployment: Deployment | None = None
        self.monitor: TransportMonitor | None = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self.dispatcher: LoopDispatcher | None = None
        self._answering = 0  # this link's share of dispatcher.answering
        self.session: Any = None
        self._on_status = on_status or (lambda _: None)
        self._one_way: list[OneWayProxy] = []
        self._calls: list[CallProxy] = []
        self._mirrors: list[TimeMirror] = []
        self._declared: list[Any] = []
        self._token: Any = None
        self._presence_changed: asyncio.Event | None = None
        self.received = 0
        self.rejected = 0
        self._last_seq: dict[str, tuple[int, int]] = {}
        self._appeared: set[str] = set()
        self._outgoing: list[Connection] = list(plan.outgoing)
        self._incoming: list[Connection] = list(plan.incoming)

    # ------------------------------------------------------------------ building
    def attach(self, deployment: Deployment) -> None:
        """The deployment's ``connector``: add this node's monitor, connect every cross-node output
        to its proxy (each remote input a local proxy stands in for)."""
        self.deployment = deployment
        _links[deployment] = self
        index = self.plan.nodes.index(self.node)
        monitor = TransportMonitor(
            monitor_name(self.node),
            base_id=MONITOR_BASE_ID + 0x100 * index,
            node=self.node,
            on_shutdown=self._withdraw,
        )
        self.monitor = monitor
        deployment.instances[monitor.name] = monitor
        placement = dict(self.plan.placement)
        for node in self.plan.nodes:
            placement[monitor_name(node)] = node
        for node in self.plan.nodes:
            for c in monitor_connections(self.topology, node):
                if node == self.node and placement[c.target] == self.node:
                    target = deployment.instances[c.target].input_callable(
                        c.target_port, c.target_index
                    )
                    monitor.connect_output(c.source_port, c.source_index, target)
                elif node == self.node:
                    self._outgoing.append(c)
                elif placement[c.target] == self.node:
                    self._incoming.append(c)
        for c in self._outgoing:
            peer = placement[c.target]
            source = deployment.instances[c.source]
            source.connect_output(c.source_port, c.source_index, self._proxy(c, peer))

    def _port_type(self, c: Connection) -> Any:
        if c.target in self.topology.classes:
            return self.topology.model(c.target).inputs[c.target_port].port_type
        raise KeyError(c.target)

    def _carriage(self, c: Connection) -> Carriage:
        return carriage(self.topology, c)

    def _proxy(self, c: Connection, peer: str) -> Callable[..., Any]:
        kind = self._carriage(c)
        codec = PortCodec(self._port_type(c))
        if kind is Carriage.ONE_WAY:
            echo = self._echo if c.origin == "event" else None
            proxy = OneWayProxy(
                self, c, codec, peer, self.offline.get(output_name(c), "buffer"), echo
            )
            self._one_way.append(proxy)
            return proxy.send
        if kind is Carriage.TIME:
            mirror = TimeMirror(self, c, peer)
            self._mirrors.append(mirror)
            return mirror
        kind_of = ParamProxy if codec.port_type is PrmGet else CallProxy
        call = kind_of(self, c, codec, peer)
        self._calls.append(call)
        return call

    def _echo(self, record: Any) -> None:
        # the node's own events, for its own console (``fprimepy run --node`` prints them)
        if self.deployment is not None:
            self.deployment.unlogged_event(record)

    # ------------------------------------------------------------------ session
    def open(self) -> None:
        """Open the session, declare every publisher, subscriber, queryable and this node's token."""
        import zenoh

        if self.deployment is None:
            raise RuntimeError("NodeLink.open() before attach(): build the Deployment first")
        self.loop = asyncio.get_running_loop()
        self.dispatcher = LoopDispatcher.of(self.loop)
        self._presence_changed = asyncio.Event()
        try:
            self.session = zenoh.open(zenoh_config(self.config))
        except zenoh.ZError as exc:
            from fprimepy.errors import RuntimeFault

            raise RuntimeFault(
                f"node {self.node}: cannot open the Zenoh session "
                f"(listen {', '.join(self.config.listen) or '-'}): {exc}"
            ) from None
        session = self.session
        try:
            for proxy in self._one_way:
                proxy.publisher = session.declare_publisher(
                    proxy.key, congestion_control=zenoh.CongestionControl.BLOCK
                )
                self._declared.append(proxy.publisher)
                proxy.refresh()
            for call in self._queriers():
                call.querier = session.declare_querier(
                    call.key,
                    target=zenoh.QueryTarget.BEST_MATCHING,
                    consolidation=zenoh.ConsolidationMode.NONE,  # replies are not held back
                    timeout=self.config.timeout,
                    congestion_control=zenoh.CongestionControl.BLOCK,
                )
                self._declared.append(call.querier)
            for c in self._incoming:
                self._declare_incoming(c)
            self._declared.append(
                session.liveliness().declare_subscriber(
                    f"{self.prefix}/node/*", self._on_liveliness, history=True
                )
            )
            self._token = session.liveliness().declare_token(f"{self.prefix}/node/{self.node}")
        except BaseException:
            self._close_session()
            raise
        self._on_status(
            f"transport: node {self.node} ({self.config.mode}) listening on "
            f"{', '.join(self.config.listen) or '-'}, connecting to "
            f"{', '.join(self.config.connect) or '-'}"
        )

    def _queriers(self) -> list[CallProxy | TimeMirror]:
        return [*self._calls, *self._mirrors]

    def _declare_incoming(self, c: Connection) -> None:
        assert self.deployment is not None and self.loop is not None
        session = self.session
        instance = self.deployment.instances[c.target]
        target = instance.input_callable(c.target_port, c.target_index)
        codec = PortCodec(self._port_type(c))
        name = output_name(c)
        if self._carriage(c) is Carriage.ONE_WAY:
            key = _key(self.prefix, "msg", c)
            bulk = instance.input_bulk_callable(c.target_port, c.target_index)

            def consume(payload: bytes) -> None:
                self._arrive(name, codec, target, payload, bulk)

            self._declared.append(session.declare_subscriber(key, StreamBridge(self.loop, consume)))
            return
        import zenoh

        key_expr = zenoh.KeyExpr(_key(self.prefix, "call", c))  # parsed once, not per reply
        dispatcher = self.dispatcher
        assert dispatcher is not None

        def on_query(query: Any) -> None:  # a Zenoh thread: hand over, never block
            payload = query.payload.to_bytes() if query.payload is not None else b""

            def work() -> None:
                with query:  # finalized on exit, so the caller's get completes at once
                    query.reply(key_expr, self._answer(codec, target, payload))

            dispatcher.submit(work)

        self._declared.append(
            session.declare_queryable(
                key_expr, zenoh.handlers.Callback(on_query, indirect=False), complete=True
            )
        )
        dispatcher.answer(1)
        self._answering += 1

    def _answer(self, codec: PortCodec, target: Callable[..., Any], payload: bytes) -> bytes:
        try:
            args = codec.decode_args(decode_request(payload))
            result = target(*args)
            return encode_reply_ok(
                codec.encode_result(result) if codec.returns is not None else b""
            )
        except Exception as exc:  # becomes an error reply, never a silent empty one
            return encode_reply_error(f"{type(exc).__name__}: {exc}")

    def _arrive(
        self,
        name: str,
        codec: PortCodec,
        target: Callable[..., Any],
        payload: bytes,
        bulk: BulkInput | None = None,
    ) -> None:
        """Deliver one publication (a batch) of connection ``name``: to an async input, the whole
        batch in one queue operation (``bulk``); otherwise message by message."""
        # plain-number arguments: every message checked at once and unpacked when it is taken
        # (from the queue); otherwise body by body
        plain: Iterator[tuple[Any, ...]] | None
        bodies: list[bytes] = []
        try:
            epoch, first_seq = decode_batch_header(payload)
            plain = codec.iter_batch_args(payload)
            if plain is None:
                bodies = decode_batch(payload).bodies
        except WireError as exc:
            self._report("DELIVERY_FAULT", name, f"undecodable message: {exc}")
            return
        count = len(bodies) if plain is None else length_hint(plain)
        skip = 0
        last = self._last_seq.get(name)
        if last is not None and last[0] == epoch:
            skip = max(last[1] + 1 - first_seq, 0)  # duplicates
            if last[1] + 1 < first_seq and self.monitor is not None:
                self.monitor.MESSAGES_LOST(self.node, first_seq - last[1] - 1, name[:120])
        if skip >= count:
            return
        self._last_seq[name] = (epoch, first_seq + count - 1)
        self.received += count - skip

        def fault(exc: Exception) -> None:
            if isinstance(exc, QueueFullError):
                self.rejected += 1
                self._report("QUEUE_FULL_ON_ARRIVAL", name, str(exc))
            elif isinstance(exc, WireError):
                self._report("DELIVERY_FAULT", name, f"undecodable message: {exc}")
            else:
                self._report("DELIVERY_FAULT", name, f"{type(exc).__name__}: {exc}")

        arguments: Iterable[tuple[Any, ...]]
        if plain is not None:
            for _ in range(skip):  # duplicates
                next(plain)
            arguments = plain
        else:
            decoded = []
            for body in bodies[skip:]:
                try:
                    decoded.append(codec.decode_args(body))
                except WireError as exc:
                    fault(exc)
            arguments = decoded
        if bulk is not None:
            try:
                bulk(arguments, lambda _args, exc: fault(exc))
            except Exception as exc:  # a bug, reported as the message-by-message path would
                fault(exc)
            return
        for args in arguments:
            try:
                target(*args)
            except Exception as exc:
                fault(exc)

    def _report(self, event: str, connection: str, error: str) -> None:
        if self.monitor is not None:
            getattr(self.monitor, event)(self.node, connection[:120], error[:200])

    # ------------------------------------------------------------------ presence
    def _on_liveliness(self, sample: Any) -> None:  # a Zenoh thread
        import zenoh

        node = str(sample.key_expr).rsplit("/", 1)[-1]
        up = sample.kind == zenoh.SampleKind.PUT
        if self.dispatcher is not None:
            self.dispatcher.submit(lambda: self._presence(node, up))

    def _presence(self, node: str, up: bool) -> None:
        if node == self.node or self.present.get(node, False) == up:
            return
        self.present[node] = up
        for proxy in self._one_way:
            if proxy.peer == node:
                proxy.refresh()
        returned = up and node in self._appeared
        self._appeared.add(node)
        if self._presence_changed is not None:
            self._presence_changed.set()
        monitor = self.monitor
        if up:
            if monitor is not None:
                monitor.PEER_UP(self.node, node)
            for mirror in self._mirrors:
                if mirror.peer == node:
                    mirror.sync()
            for proxy in self._one_way:
                if proxy.peer != node:
                    continue
                count = proxy.flush()
                if count and monitor is not None:
                    monitor.MESSAGES_DELIVERED(self.node, count, proxy.name[:120], node)
                new = proxy.dropped - proxy.dropped_reported
                if new and monitor is not None:
                    proxy.dropped_reported = proxy.dropped
                    monitor.MESSAGES_DROPPED(self.node, new, proxy.name[:120], node)
            if returned:
                self._register_again(node)
        elif monitor is not None:
            monitor.PEER_LOST(self.node, node)

    def _register_again(self, node: str) -> None:
        """A node came back (restarted): register the local commands with its dispatcher again."""
        if self.deployment is None:
            return
        for proxy in self._one_way:
            if proxy.peer == node and proxy.codec.port_type is CmdReg:
                self.deployment.instances[proxy.connection.source].register_commands()

    async def wait_for_peers(self, within: float | None = None) -> bool:
        """Wait (at most ``within`` seconds, default the node's ``wait``) until every node this one
        exchanges with is present; ``True`` if they all are."""
        assert self._presence_changed is not None
        deadline = _time.monotonic() + (self.config.wait if within is None else within)
        while not all(self.present.get(p, False) for p in self.plan.peers):
            remaining = deadline - _time.monotonic()
            if remaining <= 0:
                return False
            self._presence_changed.clear()
            try:
                await asyncio.wait_for(self._presence_changed.wait(), remaining)
            except TimeoutError:
                return False
        return True

    async def wait_for_time(self, within: float = 2.0) -> bool:
        """Wait (at most ``within`` seconds) until every time mirror whose time node is present
        has measured its offset; ``True`` if they all have."""
        deadline = _time.monotonic() + within
        while not all(m.synced for m in self._mirrors if self.present.get(m.peer, False)):
            if _time.monotonic() > deadline:
                return False
            await asyncio.sleep(0.01)
        return True

    @property
    def time_node(self) -> str | None:
        """The node that runs the topology's time source (``None`` without a ``time`` pattern)."""
        source = self.topology.spec.patterns.time
        return self.plan.placement.get(source) if source is not None else None

    def clock_note(self) -> str:
        """What the times of this node's log are, in one line."""
        node = self.time_node
        if node is None:
            return f"times: node {self.node}'s own clock (the topology has no time source)"
        if node == self.node:
            return (
                f"times: UTC on node {node}'s clock (its time source); every node stamps its "
                "events on this clock"
            )
        return (
            f"times: UTC on node {node}'s clock (its time source): this node stamps its events "
            f"with its own clock plus the offset measured from {node}"
        )

    def statistics(self) -> LinkStatistics:
        return LinkStatistics(
            sent=sum(p.sent for p in self._one_way),
            received=self.received,
            held=sum(len(p.held) for p in self._one_way),
            dropped=sum(p.dropped for p in self._one_way),
            rejected_on_arrival=self.rejected,
            calls=sum(c.calls for c in self._calls),
            failed_calls=sum(c.failed for c in self._calls),
        )

    # ------------------------------------------------------------------ closing
    def _withdraw(self) -> None:
        if self._token is not None:
            try:
                self._token.undeclare()
            finally:
                self._token = None

    def _close_session(self) -> None:
        self._withdraw()
        if self.dispatcher is not None:
            self.dispatcher.answer(-self._answering)
        self._answering = 0
        for entity in reversed(self._declared):
            try:
                entity.undeclare()
            except Exception:  # already gone with its session
                continue
        self._declared.clear()
        for proxy in self._one_way:
            proxy.publisher = None
            proxy.refresh()
        for call in self._queriers():
            call.querier = None
        session, self.session = self.session, None
        if session is not None:
            session.close()

    async def close(self) -> None:
        """Undeclare everything and close the session (off the loop thread, as Zenoh advises)."""
        if self.session is None:
            return
        for proxy in self._one_way:
            proxy.send_pending()
        await asyncio.sleep(0.05)  # let the last publications leave
        loop = asyncio.get_running_loop()
        await loop.run_in_executor(None, self._close_session)
        self.dispatcher = None

    async def __aenter__(self) -> NodeLink:
        self.open()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()
