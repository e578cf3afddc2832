"""Benchmark of cross-process ports over Zenoh, against bare Zenoh measured in the same run.

Two processes on 127.0.0.1. This one runs node ``a`` of a two-node topology; a child runs node
``b`` with ``fprimepy run --node b``. A second pair of sessions does the same jobs with bare Zenoh
(a child with a plain subscriber and queryable). Every Zenoh session has an explicit loopback
configuration (``fprimepy.transport.zenoh_config``: listen/connect on 127.0.0.1, multicast
scouting off). The figures, each measured ``--reps`` times (at least 3), interleaved with its
baseline by :func:`harness.compare` (baseline then ours, then ours then baseline ...):

* ``throughput`` (msg/s, higher is better): bursts (``--bursts`` per measurement) of ``--messages``
  U32 messages, each from the first send to the receiver's handling of the last one, confirmed by
  a message back. Ours: an async port call per message from ``a`` to a component of ``b``
  (fprimepy packs up to :data:`BATCH` = 256 messages of one turn of the loop into one
  publication; node ``b`` queues each publication on the component's queue in one operation,
  unpacking each message when its handler runs). Baseline, the *same batching and encoding*
  done by hand: a ``send(value)`` per message that packs the U32 big-endian with ``struct`` (as
  fprimepy's codec does) and publishes every 256 as one ``put``; the peer's subscriber callback
  unpacks each U32 and calls a handler per message.
  ``throughput_ratio`` = ours / baseline, target >= 0.5. Measured on 2 shared vCPUs (load
  average 0.9 to 2.9; the machine's speed itself varied twofold within the hour), ``--reps 3``,
  seven runs: 0.59 to 0.82, median 0.65 (ours 460k to 960k msg/s, the baseline 680k to 1.4M).
  Before this, in the same hours: 0.53 to 0.69 (median 0.61) with components still built
  through their ``__dict__`` (every attribute access of a handler about 3 times slower on
  CPython 3.11), 0.52 to 0.59 with messages of plain numbers still framed by a length and the
  one-argument sender taking ``*args``; it was 0.12 when each message was queued on its own.
  Both sides are CPU-bound on two cores: per message, node ``a`` spends about 1.1 us of CPU
  against the twin's 0.7, node ``b`` 1.1 us against 0.7 (a port call through an
  ``OutputPort``, a handler called through a ``functools.partial`` with its index).
* ``throughput_unbatched`` (msg/s): ours again against bare Zenoh with one ``put`` per message (the
  baseline this benchmark used to have; shown for reference, no target).
* ``rtt`` (ms, lower is better): median round trip, over ``--calls`` calls, of a sync port call
  with a U32 result from ``a`` to ``b``, against a bare blocking Zenoh ``get`` answered in the
  peer's queryable callback. ``rtt_ratio`` = ours / baseline, target <= 2; ``rtt_ms`` is ours.
  Measured in the same runs: 1.11 to 1.99, median 1.39 (ours 0.50 to 1.33 ms: the high
  figures in the machine's slow spells, when the baseline took 0.7 ms too); 1.40 to 2.17
  before node ``a``, which answers no calls, waited for its replies inside Zenoh (a reply
  callback handing each reply to the waiting thread cost a thread switch, about 0.1 ms here).

The last line printed is one JSON object (:func:`harness.print_summary`)::

    {"bench": "transport", "reps": 3, "load": {...}, "figures": {"throughput": {"baseline": ..,
     "ours": .., "ratio": .., ...}, ...}, "throughput_ratio": T, "rtt_ratio": R, "rtt_ms": M, ...}

Run: ``python tools/bench/transport.py [--reps N] [--messages N] [--bursts N] [--calls N]
[--profile DIR]``; ``--profile DIR`` also writes cProfile statistics of both fprimepy nodes
(``a.prof`` of fprimepy's measurements in this process, ``b.prof`` of the whole node ``b``).
"""

from __future__ import annotations

import argparse
import asyncio
import cProfile
import os
import socket
import statistics
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Coroutine
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for extra in (str(ROOT), str(HERE)):
    if extra not in sys.path:
        sys.path.insert(0, extra)

from harness import Load, add_reps_argument, compare, print_summary  # noqa: E402

from fprimepy import U32, ActiveComponent, Port, async_input, output, sync_input  # noqa: E402
from fprimepy.transport.link import BATCH  # noqa: E402

SENTINEL = 0xFFFF_FFFF
_U32 = struct.Struct(">I")  # fprimepy's codec packs a U32 argument so (big-endian)

TOPOLOGY = """\
topology: TransportBench
instances:
  source: {class: transport.Source, node: a}
  sink:   {class: transport.Sink, node: b, base_id: 0x100, queue_size: 1000000}
connections:
  - source.dataOut -> sink.dataIn
  - source.pingOut -> sink.pingIn
  - sink.doneOut -> source.doneIn
"""


class Data(Port):
    value: U32


class Done(Port):
    count: U32


class Ping(Port, returns=U32):
    value: U32


class Source(ActiveComponent):
    dataOut = output(Data)
    pingOut = output(Ping)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.done: asyncio.Future[int] | None = None

    @async_input(Done)
    def doneIn(self, index: int, count: int) -> None:
        if self.done is not None and not self.done.done():
            self.done.set_result(count)


class Sink(ActiveComponent):
    doneOut = output(Done)

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.count = 0

    @async_input(Data, queue_full="block")
    def dataIn(self, index: int, value: int) -> None:
        if value == SENTINEL:
            self.doneOut(self.count)
            self.count = 0
        else:
            self.count += 1

    @sync_input(Ping)
    def pingIn(self, index: int, value: int) -> int:
        return value


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _child(args: list[str]) -> subprocess.Popen[str]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(HERE)])}
    return subprocess.Popen(
        [sys.executable, *args],
        stdin=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        text=True,
        env=env,
    )


def _end(child: subprocess.Popen[str]) -> None:
    if child.stdin is not None:
        child.stdin.close()
    if child.poll() is None:
        child.terminate()
    try:
        child.wait(10)
    except subprocess.TimeoutExpired:
        child.kill()
        child.wait(5)


# ------------------------------------------------------------------ bare Zenoh (node b's twin)
def bare_peer(listen: str, connect: str) -> None:
    """The bare Zenoh counterpart of node b: unpack every U32 of a sample and hand it to a
    handler (which counts, and answers the count at the sentinel); answer queries; until stdin
    closes."""
    import zenoh

    from fprimepy.transport import NodeConfig, zenoh_config

    with zenoh.open(zenoh_config(NodeConfig("bare-b", listen=(listen,), connect=(connect,)))) as s:
        done = s.declare_publisher(
            "bench/bare/done", congestion_control=zenoh.CongestionControl.BLOCK
        )
        count = [0]

        def handle(value: int) -> None:  # the twin of Sink.dataIn
            if value == SENTINEL:
                done.put(_U32.pack(count[0]))
                count[0] = 0
            else:
                count[0] += 1

        def on_sample(sample: Any) -> None:  # one U32 or a batch of them, one after the other
            for (value,) in _U32.iter_unpack(sample.payload.to_bytes()):
                handle(value)

        def on_query(query: Any) -> None:
            query.reply("bench/bare/ping", query.payload.to_bytes() if query.payload else b"")

        sub = s.declare_subscriber("bench/bare/data", on_sample)
        qbl = s.declare_queryable("bench/bare/ping", on_query)
        sys.stdin.read()
        sub.undeclare()
        qbl.undeclare()
        done.undeclare()


class Bare:
    """Node a's bare Zenoh twin: a publisher, a subscriber for the count back, blocking gets."""

    def __init__(self, session: Any) -> None:
        import zenoh

        self.session = session
        self.got: list[int] = []
        self.arrived = threading.Event()

        def on_done(sample: Any) -> None:
            self.got.append(_U32.unpack(sample.payload.to_bytes())[0])
            self.arrived.set()

        self.sub = session.declare_subscriber("bench/bare/done", on_done)
        self.pub = session.declare_publisher(
            "bench/bare/data", congestion_control=zenoh.CongestionControl.BLOCK
        )

    def ready(self) -> bool:
        replies = self.session.get("bench/bare/ping", payload=b"x", timeout=1.0)
        return bool(self.pub.matching_status.matching) and any(r.ok is not None for r in replies)

    def _finish(self, n: int, start: float) -> float:
        if not self.arrived.wait(60):
            raise RuntimeError("the bare peer did not answer within 60 s")
        elapsed = time.perf_counter() - start
        if self.got[-1] != n:
            raise RuntimeError(f"{self.got[-1]} of {n} bare messages arrived")
        return n / elapsed

    def burst(self, n: int) -> float:
        """``n`` messages and the sentinel, :data:`BATCH` per publication, as fprimepy sends."""
        self.arrived.clear()
        put, pack, join = self.pub.put, _U32.pack, b"".join
        pending: list[bytes] = []

        def send(value: int) -> None:  # the twin of an async port call
            pending.append(pack(value))
            if len(pending) >= BATCH:
                put(join(pending))
                pending.clear()

        start = time.perf_counter()
        for i in range(n):
            send(i)
        send(SENTINEL)
        if pending:
            put(join(pending))
        return self._finish(n, start)

    def burst_unbatched(self, n: int) -> float:
        """``n`` messages and the sentinel, one publication each."""
        self.arrived.clear()
        put, pack = self.pub.put, _U32.pack
        start = time.perf_counter()
        for i in range(n):
            put(pack(i))
        put(pack(SENTINEL))
        return self._finish(n, start)

    def call(self, i: int) -> float:
        t0 = time.perf_counter()
        replies = list(self.session.get("bench/bare/ping", payload=_U32.pack(i), timeout=5.0))
        elapsed = time.perf_counter() - t0
        if not replies or replies[0].ok is None:
            raise RuntimeError("a bare query got no reply")
        return elapsed

    def calls(self, n: int) -> float:
        """The median round trip of ``n`` gets, in milliseconds."""
        return statistics.median(self.call(i) for i in range(n)) * 1e3

    def close(self) -> None:
        self.sub.undeclare()
        self.pub.undeclare()


# ------------------------------------------------------------------ both, interleaved
def _rate(rates: list[float]) -> float:
    """Messages per second over bursts of equal size, from each burst's rate."""
    return len(rates) / sum(1 / r for r in rates)


async def measure(
    folder: Path, messages: int, bursts: int, calls: int, reps: int, profile: Path | None
) -> tuple[dict[str, Any], float]:
    """Node a and the bare twin side by side; :func:`harness.compare` alternates them, from a
    worker thread, while this loop's thread runs fprimepy's side of each measurement."""
    import zenoh

    from fprimepy.topology import Deployment, load_topology
    from fprimepy.transport import NodeConfig, NodeLink, plan_node, zenoh_config

    path = folder / "bench.yaml"
    path.write_text(TOPOLOGY, encoding="utf-8")
    topology = load_topology(path)
    a, b = f"tcp/127.0.0.1:{free_port()}", f"tcp/127.0.0.1:{free_port()}"
    bare_a, bare_b = f"tcp/127.0.0.1:{free_port()}", f"tcp/127.0.0.1:{free_port()}"
    node_b = [
        *("-m", "fprimepy.cli", "run", str(path), "--node", "b", "--quiet"),
        *("--zenoh-listen", b, "--zenoh-connect", a, "--zenoh-timeout", "5"),
    ]
    if profile is not None:
        node_b = ["-m", "cProfile", "-o", str(profile / "b.prof"), *node_b]
    children = [_child(node_b), _child([str(HERE / "transport.py"), "--bare-peer", bare_b, bare_a])]
    profiler = cProfile.Profile() if profile is not None else None
    try:
        plan = plan_node(topology, "a")
        link = NodeLink(topology, plan, NodeConfig("a", listen=(a,), connect=(b,), timeout=5.0))
        dep = Deployment(topology, instances=plan.instances, connector=link.attach)
        bare_config = NodeConfig("bare-a", listen=(bare_a,), connect=(bare_b,))
        with zenoh.open(zenoh_config(bare_config)) as session:
            bare = Bare(session)
            async with link, dep.running():
                if not await link.wait_for_peers(30.0):
                    raise RuntimeError("node b did not appear within 30 s")
                deadline = time.monotonic() + 30
                while not bare.ready():
                    if time.monotonic() > deadline:
                        raise RuntimeError("the bare peer did not appear within 30 s")
                    await asyncio.sleep(0.05)
                source: Any = dep["source"]  # transport.Source (this file, imported by its name)
                loop = asyncio.get_running_loop()

                async def ours_bursts() -> float:
                    return _rate([await burst(messages) for _ in range(bursts)])

                def bare_bursts(unbatched: bool = False) -> float:
                    send = bare.burst_unbatched if unbatched else bare.burst
                    return _rate([send(messages) for _ in range(bursts)])

                async def burst(n: int) -> float:
                    source.done = loop.create_future()
                    send = source.dataOut
                    start = time.perf_counter()
                    for i in range(n):
                        send(i)
                    send(SENTINEL)
                    count = await asyncio.wait_for(source.done, 60.0)
                    elapsed = time.perf_counter() - start
                    if count != n:
                        raise RuntimeError(f"{count} of {n} messages arrived")
                    return n / elapsed

                async def round_trips(n: int) -> float:
                    ping, clock = source.pingOut, time.perf_counter
                    rtts = []
                    for i in range(n):
                        t0 = clock()
                        if ping(i) != i:
                            raise RuntimeError("a port call returned a wrong result")
                        rtts.append(clock() - t0)
                    return statistics.median(rtts) * 1e3

                def on_loop(make: Callable[[], Coroutine[Any, Any, float]]) -> Callable[[], float]:
                    """One measurement, run on the loop's thread (profiled there if asked)."""

                    async def profiled() -> float:
                        if profiler is not None:
                            profiler.enable()  # this thread only: the loop's
                        try:
                            return await make()
                        finally:
                            if profiler is not None:
                                profiler.disable()

                    return lambda: asyncio.run_coroutine_threadsafe(profiled(), loop).result()

                warm = min(messages, 2000)
                await burst(warm)
                await round_trips(100)
                await asyncio.to_thread(bare.burst, warm)
                await asyncio.to_thread(bare.burst_unbatched, warm)
                await asyncio.to_thread(bare.calls, 100)
                ours_burst = on_loop(ours_bursts)
                figures = {
                    "throughput": ("msg/s", bare_bursts, ours_burst),
                    "throughput_unbatched": ("msg/s", lambda: bare_bursts(True), ours_burst),
                    "rtt": ("ms", lambda: bare.calls(calls), on_loop(lambda: round_trips(calls))),
                }
                load_start = Load.now()
                comparisons = await asyncio.to_thread(
                    compare, figures, reps, progress=lambda line: print(line, file=sys.stderr)
                )
            bare.close()
        if profiler is not None and profile is not None:
            profiler.dump_stats(str(profile / "a.prof"))
        return comparisons, load_start
    finally:
        for child in children:
            _end(child)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    add_reps_argument(parser)
    parser.add_argument("--messages", type=int, default=100_000, help="messages per burst")
    parser.add_argument("--bursts", type=int, default=3, help="bursts per measurement")
    parser.add_argument("--calls", type=int, default=2000, help="round trips per measurement")
    parser.add_argument("--profile", type=Path, metavar="DIR", help="write a.prof and b.prof")
    parser.add_argument("--bare-peer", nargs=2, metavar=("LISTEN", "CONNECT"))
    args = parser.parse_args()
    if args.bare_peer:
        bare_peer(*args.bare_peer)
        return
    if args.profile is not None:
        args.profile.mkdir(parents=True, exist_ok=True)
        args.profile = args.profile.resolve()
    with tempfile.TemporaryDirectory() as tmp:
        comparisons, load_start = asyncio.run(
            measure(Path(tmp), args.messages, args.bursts, args.calls, args.reps, args.profile)
        )
    throughput, unbatched, rtt = (
        comparisons["throughput"],
        comparisons["throughput_unbatched"],
        comparisons["rtt"],
    )

    def ratio(value: float | None) -> float | None:
        return None if value is None else round(value, 4)

    print_summary(
        "transport",
        comparisons,
        load_start,
        args.reps,
        throughput_ratio=ratio(throughput.ratio),
        rtt_ratio=ratio(rtt.ratio),
        rtt_ms=round(rtt.ours, 4),
        throughput_unbatched_ratio=ratio(unbatched.ratio),
        batch=BATCH,
        messages=args.messages,
        bursts=args.bursts,
        calls=args.calls,
        targets={"throughput_ratio": ">= 0.5", "rtt_ratio": "<= 2"},
    )


if __name__ == "__main__":
    main()
