"""Benchmark of the runtime's ports, each figure against a bare-asyncio baseline in the same run.

    .venv/bin/python tools/bench/ports.py [--reps N] [--messages N] [--calls N] [--instances N]

Figures (``harness.compare``: ``--reps`` interleaved repetitions, medians, ``ratio`` = ours /
baseline):

* ``async_msgs_per_s``: messages per second through an async port from one active component to
  another (batches of 100, the consumer's queue blocks when full), against a bare
  ``asyncio.Queue`` producer/consumer pair of the same capacity (target ratio >= 0.5);
* ``sync_call_ns``: nanoseconds per sync port call (output port -> the target's handler), against
  a direct call of the same bound method (best of 5 loops on each side; target ratio <= 3);
* ``attribute_ns``: nanoseconds per ``self.total += 1`` on a component (the attribute update
  of a handler), against the same on a plain object with as many instance attributes (best of
  5 loops on each side; target ratio <= 1.5). It guards the component's layout: on CPython 3.11
  an instance whose ``__dict__`` has been touched loses its specialised attribute access, and
  a component built that way took 3 times the plain object's 47 ns;
* ``start_1000_s``: seconds to load the YAML topology of 1,000 active instances and 3,000
  connections, check it and start it (every instance's task running), against creating 1,000
  ``asyncio.Queue`` s (size 8), wiring 3,000 references between them and starting 1,000 tasks
  in an ``asyncio.TaskGroup`` that each wait on their queue (target ours < 2 s; the baseline is
  the floor: no YAML, no checks, no framework);
* ``stop_1000_s``: seconds to stop the same deployment (queues drained, tasks ended, hooks run),
  against putting a stop sentinel on every bare queue and leaving the TaskGroup (the same runs
  as ``start_1000_s``).

With ``--instances N`` the last two are ``start_N_s`` and ``stop_N_s``. The last line is the JSON
summary; ``async_ratio``, ``sync_overhead``, ``attribute_ratio`` and ``start_1000_s`` (ours)
stay top-level keys.
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from harness import ROOT, Load, add_reps_argument, compare, print_summary

sys.path.insert(0, str(ROOT))

from fprimepy import ActiveComponent, PassiveComponent, Port, async_input, output, sync_input
from fprimepy.topology import Deployment, load_topology

BATCH = 100
CAPACITY = 1000


class Item(Port):
    value: int


class Producer(ActiveComponent):
    out = output(Item)
    again = output(Item)

    @async_input(Item)
    def kick(self, index: int, remaining: int) -> None:
        out = self.out
        for i in range(min(BATCH, remaining)):
            out(i)
        if remaining > BATCH:
            self.again(remaining - BATCH)


class Consumer(ActiveComponent):
    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.count = 0
        self.expected = 0
        self.done: asyncio.Future[None] | None = None

    @async_input(Item, queue_full="block")
    def take(self, index: int, value: int) -> None:
        self.count += 1
        if self.count == self.expected and self.done is not None:
            self.done.set_result(None)


class Target(PassiveComponent):
    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.total = 0

    @sync_input(Item)
    def take(self, index: int, value: int) -> None:
        self.total += value


class Caller(PassiveComponent):
    out = output(Item)


async def ports_rate(n: int) -> float:
    producer, consumer = (
        Producer("producer", queue_size=16),
        Consumer("consumer", queue_size=CAPACITY),
    )
    producer.connect_output("out", 0, consumer.input_callable("take"))
    producer.connect_output("again", 0, producer.input_callable("kick"))
    loop = asyncio.get_running_loop()
    consumer.expected, consumer.done = n, loop.create_future()
    ready = [loop.create_future(), loop.create_future()]
    tasks = [
        asyncio.create_task(c._run_lifecycle(f))
        for c, f in zip((producer, consumer), ready, strict=True)
    ]
    await asyncio.gather(*ready)
    start = time.perf_counter()
    producer.input_callable("kick")(n)
    await consumer.done
    elapsed = time.perf_counter() - start
    for c in (producer, consumer):
        c._request_stop()
    await asyncio.gather(*tasks)
    return n / elapsed


async def queue_rate(n: int) -> float:
    q: asyncio.Queue[int] = asyncio.Queue(maxsize=CAPACITY)
    done = asyncio.get_running_loop().create_future()

    async def producer() -> None:
        for i in range(n):
            await q.put(i)

    async def consumer() -> None:
        count = 0
        while count < n:
            await q.get()
            count += 1
        done.set_result(None)

    start = time.perf_counter()
    tasks = [asyncio.create_task(producer()), asyncio.create_task(consumer())]
    await done
    elapsed = time.perf_counter() - start
    await asyncio.gather(*tasks)
    return n / elapsed


def sync_calls(n: int) -> tuple[Callable[[], float], Callable[[], float]]:
    """Nanoseconds per call, best of 5 loops of ``n``: (a direct method call, a sync port call)."""
    caller, target = Caller("caller"), Target("target")
    caller.connect_output("out", 0, target.input_callable("take"))

    def via_port() -> float:
        out = caller.out
        start = time.perf_counter()
        for i in range(n):
            out(i)
        return time.perf_counter() - start

    def direct() -> float:
        take = target.take
        start = time.perf_counter()
        for i in range(n):
            take(0, i)
        return time.perf_counter() - start

    def best(loop: Callable[[], float]) -> Callable[[], float]:
        return lambda: min(loop() for _ in range(5)) / n * 1e9

    return best(direct), best(via_port)


def attribute_updates(n: int) -> tuple[Callable[[], float], Callable[[], float]]:
    """Nanoseconds per ``obj.total += 1``, best of 5 loops of ``n``: (a plain object with as
    many instance attributes as a component, a component)."""
    count = len(
        vars(Target("counted"))
    )  # vars() touches that one's __dict__, not the measured one's
    component = Target("target")

    class Plain:
        def __init__(self) -> None:
            for i in range(count - 1):
                setattr(self, f"a{i}", i)
            self.total = 0

    def loop(obj: Any) -> Callable[[], float]:
        def run() -> float:
            start = time.perf_counter()
            for _ in range(n):
                obj.total += 1
            return time.perf_counter() - start

        return lambda: min(run() for _ in range(5)) / n * 1e9

    return loop(Plain()), loop(component)


BIG_COMPONENT = """
from fprimepy import ActiveComponent, Port, async_input, output


class Hop(Port):
    value: int


class Node(ActiveComponent):
    out = output(Hop, size=3)

    received = 0

    @async_input(Hop)
    def inp(self, index: int, value: int) -> None:
        self.received += 1
"""

FANOUT = 3


def write_big_topology(folder: Path, instances: int = 1000, fanout: int = FANOUT) -> Path:
    (folder / "bench_nodes.py").write_text(BIG_COMPONENT)
    lines = ["topology: Big", "instances:"]
    for i in range(instances):
        lines.append(
            f"  n{i}: {{class: bench_nodes.Node, base_id: {0x1000 + 16 * i}, queue_size: 8}}"
        )
    lines.append("connections:")
    for i in range(instances):
        for k in range(fanout):
            lines.append(f"  - n{i}.out[{k}] -> n{(i + k + 1) % instances}.inp")
    path = folder / "big.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


async def start_big(path: Path, instances: int) -> tuple[float, float]:
    """Ours: (seconds to load, check and start the topology, seconds to stop it)."""
    start = time.perf_counter()
    topology = load_topology(path)
    deployment = Deployment(topology)
    async with deployment.running():
        started = time.perf_counter()
    stopped = time.perf_counter()
    direct = sum(1 for c in topology.connections if c.origin == "direct")
    assert len(topology.spec.instances) == instances and direct == FANOUT * instances, (
        len(topology.spec.instances),
        direct,
    )
    return started - start, stopped - started


async def bare_big(instances: int, fanout: int = FANOUT) -> tuple[float, float]:
    """The floor: (seconds to create, wire and start bare queues and tasks, seconds to stop)."""
    loop = asyncio.get_running_loop()
    received = [0] * instances

    async def node(i: int, inbox: asyncio.Queue[int | None], ready: asyncio.Future[None]) -> None:
        ready.set_result(None)
        while await inbox.get() is not None:
            received[i] += 1

    start = time.perf_counter()
    queues: list[asyncio.Queue[int | None]] = [asyncio.Queue(maxsize=8) for _ in range(instances)]
    outs = [[queues[(i + k + 1) % instances] for k in range(fanout)] for i in range(instances)]
    ready = [loop.create_future() for _ in range(instances)]
    async with asyncio.TaskGroup() as group:
        for i in range(instances):
            group.create_task(node(i, queues[i], ready[i]))
        await asyncio.gather(*ready)
        started = time.perf_counter()
        for inbox in queues:
            inbox.put_nowait(None)
    stopped = time.perf_counter()
    assert sum(map(len, outs)) == fanout * instances
    return started - start, stopped - started


class Phases:
    """One side's start-and-stop runs: :meth:`start` runs afresh, :meth:`stop` reads that run."""

    def __init__(self, run: Callable[[], tuple[float, float]]) -> None:
        self.run = run
        self.last = (0.0, 0.0)

    def start(self) -> float:
        gc.collect()
        self.last = self.run()
        return self.last[0]

    def stop(self) -> float:
        return self.last[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    add_reps_argument(parser)
    parser.add_argument("--messages", type=int, default=200_000, help="per async-port run")
    parser.add_argument("--calls", type=int, default=1_000_000, help="per sync-call loop")
    parser.add_argument("--instances", type=int, default=1000, help="of the big topology")
    args = parser.parse_args()
    load_start = Load.now()
    n = args.instances
    direct, via_port = sync_calls(args.calls)
    plain, component = attribute_updates(args.calls)
    with tempfile.TemporaryDirectory() as tmp:
        path = write_big_topology(Path(tmp), n)
        ours = Phases(lambda: asyncio.run(start_big(path, n)))
        bare = Phases(lambda: asyncio.run(bare_big(n)))
        gc.collect()
        comparisons = compare(
            {
                "async_msgs_per_s": (
                    "msg/s",
                    lambda: asyncio.run(queue_rate(args.messages)),
                    lambda: asyncio.run(ports_rate(args.messages)),
                ),
                "sync_call_ns": ("ns", direct, via_port),
                "attribute_ns": ("ns", plain, component),
                f"start_{n}_s": ("s", bare.start, ours.start),
                f"stop_{n}_s": ("s", bare.stop, ours.stop),
            },
            args.reps,
            progress=lambda line: print(line, flush=True),
        )
    start_figure = comparisons[f"start_{n}_s"]
    print_summary(
        "ports",
        comparisons,
        load_start,
        args.reps,
        async_ratio=round(comparisons["async_msgs_per_s"].ratio or 0.0, 3),
        sync_overhead=round(comparisons["sync_call_ns"].ratio or 0.0, 3),
        attribute_ratio=round(comparisons["attribute_ns"].ratio or 0.0, 3),
        **{f"start_{n}_s": round(start_figure.ours, 3)},
        messages=args.messages,
        calls=args.calls,
        instances=n,
    )


if __name__ == "__main__":
    main()
