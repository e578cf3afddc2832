"""Benchmark of the runtime's ports, against baselines measured in the same run.

Prints three results and, as its last line, one JSON object:

* ``async_ratio``: messages per second through an async port between two active components,
  divided by the messages per second of a bare ``asyncio.Queue`` producer/consumer pair (target >= 0.5);
* ``sync_overhead``: time of a sync port call divided by a direct method call (target <= 3);
* ``start_1000_s``: seconds to load, check and start a topology of 1,000 instances and 3,000
  connections (target < 2).

Run: ``python tools/bench/ports.py [--messages N]``.
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fprimepy import ActiveComponent, PassiveComponent, Port, async_input, output, sync_input  # noqa: E402
from fprimepy.topology import Deployment, load_topology  # noqa: E402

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


def sync_overhead(n: int) -> float:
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

    ports = min(via_port() for _ in range(5))
    calls = min(direct() for _ in range(5))
    return ports / calls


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


def write_big_topology(folder: Path, instances: int = 1000, fanout: int = 3) -> Path:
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


async def start_big(path: Path) -> float:
    start = time.perf_counter()
    topology = load_topology(path)
    deployment = Deployment(topology)
    async with deployment.running():
        elapsed = time.perf_counter() - start
    direct = sum(1 for c in topology.connections if c.origin == "direct")
    assert len(topology.spec.instances) == 1000 and direct == 3000, (
        len(topology.spec.instances),
        direct,
    )
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--messages", type=int, default=200_000)
    args = parser.parse_args()
    gc.collect()
    ours = max(asyncio.run(ports_rate(args.messages)) for _ in range(3))
    bare = max(asyncio.run(queue_rate(args.messages)) for _ in range(3))
    overhead = sync_overhead(1_000_000)
    with tempfile.TemporaryDirectory() as tmp:
        path = write_big_topology(Path(tmp))
        start_s = min(asyncio.run(start_big(path)) for _ in range(3))
    print(f"async port:      {ours:,.0f} msg/s; bare asyncio.Queue: {bare:,.0f} msg/s")
    print(f"sync port call:  {overhead:.2f} x a direct method call")
    print(f"1,000 instances: loaded, checked and started in {start_s:.2f} s")
    result = {
        "bench": "ports",
        "async_ratio": round(ours / bare, 3),
        "sync_overhead": round(overhead, 3),
        "start_1000_s": round(start_s, 3),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
