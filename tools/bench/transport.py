"""Benchmark of cross-process ports over Zenoh, against bare Zenoh measured in the same run.

Two processes on 127.0.0.1. This one runs node ``a`` of a two-node topology; a child runs node
``b`` with ``fprimepy run --node b``. Then the same shapes with bare Zenoh (a child with a plain
subscriber and queryable). Prints the results and, as its last line, one JSON object:

* ``throughput_ratio``: messages per second through an async port from ``a`` to ``b`` (first send
  to the receiving component's handler of the last one, confirmed by a message back), divided by
  the same with a bare Zenoh publisher and a subscriber callback (target >= 0.5);
* ``rtt_ratio``: median round trip of a sync port call with a result from ``a`` to ``b``, divided by
  the median of a bare blocking Zenoh ``get`` answered in the queryable's callback (target <= 2);
* ``rtt_ms``: that median round trip of a port call, in milliseconds.

Run: ``python tools/bench/transport.py [--messages N] [--calls N]``.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for extra in (str(ROOT), str(HERE)):
    if extra not in sys.path:
        sys.path.insert(0, extra)

from fprimepy import U32, ActiveComponent, Port, async_input, output, sync_input  # noqa: E402

SENTINEL = 0xFFFF_FFFF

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
    """The bare Zenoh counterpart of node b: count samples, answer queries; until stdin closes."""
    import zenoh

    from fprimepy.transport import NodeConfig, zenoh_config

    sentinel = SENTINEL.to_bytes(4, "big")
    with zenoh.open(zenoh_config(NodeConfig("bare-b", listen=(listen,), connect=(connect,)))) as s:
        done = s.declare_publisher(
            "bench/bare/done", congestion_control=zenoh.CongestionControl.BLOCK
        )
        count = [0]

        def on_sample(sample: Any) -> None:
            if sample.payload.to_bytes() == sentinel:
                done.put(count[0].to_bytes(4, "big"))
                count[0] = 0
            else:
                count[0] += 1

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
            self.got.append(int.from_bytes(sample.payload.to_bytes(), "big"))
            self.arrived.set()

        self.sub = session.declare_subscriber("bench/bare/done", on_done)
        self.pub = session.declare_publisher(
            "bench/bare/data", congestion_control=zenoh.CongestionControl.BLOCK
        )

    def ready(self) -> bool:
        replies = self.session.get("bench/bare/ping", payload=b"x", timeout=1.0)
        return bool(self.pub.matching_status.matching) and any(r.ok is not None for r in replies)

    def burst(self, n: int) -> float:
        self.arrived.clear()
        put = self.pub.put
        start = time.perf_counter()
        for i in range(n):
            put(i.to_bytes(4, "big"))
        put(SENTINEL.to_bytes(4, "big"))
        if not self.arrived.wait(60):
            raise RuntimeError("the bare peer did not answer within 60 s")
        elapsed = time.perf_counter() - start
        if self.got[-1] != n:
            raise RuntimeError(f"{self.got[-1]} of {n} bare messages arrived")
        return n / elapsed

    def call(self, i: int) -> float:
        t0 = time.perf_counter()
        replies = list(
            self.session.get("bench/bare/ping", payload=i.to_bytes(4, "big"), timeout=5.0)
        )
        elapsed = time.perf_counter() - t0
        if not replies or replies[0].ok is None:
            raise RuntimeError("a bare query got no reply")
        return elapsed

    def close(self) -> None:
        self.sub.undeclare()
        self.pub.undeclare()


# ------------------------------------------------------------------ both, interleaved
async def measure(folder: Path, messages: int, calls: int, trials: int) -> dict[str, float]:
    """Bursts and calls alternate between fprimepy and bare Zenoh, so both see the same load."""
    import zenoh

    from fprimepy.topology import Deployment, load_topology
    from fprimepy.transport import NodeConfig, NodeLink, plan_node, zenoh_config

    path = folder / "bench.yaml"
    path.write_text(TOPOLOGY, encoding="utf-8")
    topology = load_topology(path)
    a, b = f"tcp/127.0.0.1:{free_port()}", f"tcp/127.0.0.1:{free_port()}"
    bare_a, bare_b = f"tcp/127.0.0.1:{free_port()}", f"tcp/127.0.0.1:{free_port()}"
    children = [
        _child(
            [
                *("-m", "fprimepy.cli", "run", str(path), "--node", "b", "--quiet"),
                *("--zenoh-listen", b, "--zenoh-connect", a, "--zenoh-timeout", "5"),
            ]
        ),
        _child([str(HERE / "transport.py"), "--bare-peer", bare_b, bare_a]),
    ]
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

                def call(i: int) -> float:
                    t0 = time.perf_counter()
                    source.pingOut(i)
                    return time.perf_counter() - t0

                await burst(min(messages, 2000))  # warm-up
                bare.burst(min(messages, 2000))
                ours_rate = bare_rate = 0.0
                for _ in range(trials):
                    bare_rate = max(bare_rate, bare.burst(messages))
                    ours_rate = max(ours_rate, await burst(messages))
                for i in range(100):
                    call(i)
                    bare.call(i)
                ours_rtt: list[float] = []
                bare_rtt: list[float] = []
                block = 50
                for start in range(0, calls, block):
                    bare_rtt += [bare.call(i) for i in range(start, start + block)]
                    ours_rtt += [call(i) for i in range(start, start + block)]
            bare.close()
        return {
            "ours_rate": ours_rate,
            "bare_rate": bare_rate,
            "ours_rtt": statistics.median(ours_rtt),
            "bare_rtt": statistics.median(bare_rtt),
        }
    finally:
        for child in children:
            _end(child)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    parser.add_argument("--messages", type=int, default=50_000)
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--bare-peer", nargs=2, metavar=("LISTEN", "CONNECT"))
    args = parser.parse_args()
    if args.bare_peer:
        bare_peer(*args.bare_peer)
        return
    with tempfile.TemporaryDirectory() as tmp:
        m = asyncio.run(measure(Path(tmp), args.messages, args.calls, args.trials))
    our_rate, bare_rate, our_rtt, bare_rtt = (
        m["ours_rate"],
        m["bare_rate"],
        m["ours_rtt"],
        m["bare_rtt"],
    )
    print(
        f"async port, cross-process: {our_rate:,.0f} msg/s; bare Zenoh pub/sub: {bare_rate:,.0f} msg/s"
    )
    print(
        f"sync port call round trip: median {our_rtt * 1e3:.3f} ms; "
        f"bare Zenoh get: {bare_rtt * 1e3:.3f} ms"
    )
    result = {
        "bench": "transport",
        "throughput_ratio": round(our_rate / bare_rate, 3),
        "rtt_ratio": round(our_rtt / bare_rtt, 3),
        "rtt_ms": round(our_rtt * 1e3, 4),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
