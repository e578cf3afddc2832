"""Benchmark: events carried from a deployment over the ground link to a console-side client.

    .venv/bin/python tools/bench/gds.py [--reps N] [-n EVENTS] [--limit S]

The deployment (``topologies/ref.yaml``, its clock stopped so nothing else runs) serves the ground
link on 127.0.0.1. A console-side client (a :class:`~fprimepy.gds.ground.RemoteGround`, in its own
process as ``fprimepy gds --connect`` is) connects over loopback TCP, deframes and decodes every
event and renders it as the console does: rich, each batch that arrives in one repaint, to a null
console. ``N`` events (default 20,000) are emitted by the dispatcher's ``NoOpReceived``; a run
ends when all have arrived (or after ``--limit`` seconds: the rest count as lost).

Baseline (same process, same clock, same renderer): the events rendered in-process without the
link (event logger -> subscriber -> rich), i.e. what the console costs anyway. Figures (events
per second, ``ratio`` = ours / baseline of the medians over ``--reps`` interleaved repetitions;
above 1 is faster, so the ratio is the share of the console's own rate the link keeps; the
issue states no target):

* ``events_per_s``: ours = the link with the client in its own process;
* ``same_process_events_per_s``: ours = the link with the client in the deployment's own
  process and event loop (its baseline is the same repetition's in-process run).

The last line is the JSON summary; ``events_per_s`` (ours, own process) and ``lost`` (the most
events lost in one own-process run) stay top-level keys.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from harness import ROOT, Load, add_reps_argument, compare, print_summary

sys.path.insert(0, str(ROOT))

from rich.console import Console
from rich.text import Text

from fprimepy import EventRecord, VirtualClock
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.ground import RemoteGround
from fprimepy.gds.link import GroundLink
from fprimepy.gds.records import event_text
from fprimepy.topology import Deployment, load_topology

TOPOLOGY = ROOT / "topologies" / "ref.yaml"
BATCH = 500


class Renderer:
    """Renders events as the console does: as they arrive, each batch in one repaint."""

    def __init__(self, n: int) -> None:
        self.sink = Console(
            file=open(os.devnull, "w"),  # noqa: SIM115
            width=120,
            height=50,
            force_terminal=True,
            soft_wrap=True,
        )
        self.n = n
        self.count = 0
        self.last = 0.0
        self.pending: list[Text] = []
        self.wake = asyncio.Event()
        self.done = asyncio.Event()

    def __call__(self, record: EventRecord) -> None:
        if record.name == "NoOpReceived":
            self.pending.append(event_text(record))
            self.wake.set()

    async def run(self) -> None:
        while True:
            await self.wake.wait()
            self.wake.clear()
            batch, self.pending = self.pending, []
            self.sink.print(*batch, sep="\n")
            self.count += len(batch)
            self.last = time.monotonic()
            if self.count >= self.n:
                self.done.set()

    def close(self) -> None:
        self.sink.file.close()


def _deployment(folder: str) -> Deployment:
    return Deployment(
        load_topology(TOPOLOGY),
        clock=VirtualClock(),
        overrides={"prmDb": {"path": str(Path(folder) / "params.dat")}},
    )


async def _emit(dep: Deployment, n: int) -> None:
    noop = dep["cmdDisp"].NoOpReceived  # type: ignore[attr-defined]
    for start in range(0, n, BATCH):
        for _ in range(min(BATCH, n - start)):
            noop()
        await asyncio.sleep(0)


async def _client(port: int, n: int, limit: float) -> None:
    """The console-side process: receive and render; print what arrived and when the last did."""
    renderer = Renderer(n)
    ground = RemoteGround(Dictionary.from_topology(load_topology(TOPOLOGY)))
    ground.on_event(renderer)
    await ground.connect("127.0.0.1", port)
    print("connected", flush=True)
    painter = asyncio.create_task(renderer.run())
    with contextlib.suppress(TimeoutError):
        await asyncio.wait_for(renderer.done.wait(), limit)
    painter.cancel()
    await asyncio.gather(painter, return_exceptions=True)
    await ground.close()
    renderer.close()
    print(json.dumps({"count": renderer.count, "last": renderer.last}), flush=True)


async def separate_process(n: int, folder: str, limit: float) -> tuple[float, int]:
    dep = _deployment(folder)
    link = GroundLink(dep)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        client = await asyncio.create_subprocess_exec(
            sys.executable,
            __file__,
            "--client",
            str(link.port),
            "-n",
            str(n),
            "--limit",
            str(limit),
            stdout=subprocess.PIPE,
        )
        assert client.stdout is not None
        try:
            await asyncio.wait_for(client.stdout.readline(), 30)
            await link.wait_connected(within=30)
            t0 = time.monotonic()
            await _emit(dep, n)
            out, _ = await asyncio.wait_for(client.communicate(), limit + 30)
        finally:
            if client.returncode is None:
                client.kill()
                await client.wait()
        await link.close()
    result = json.loads(out.decode().strip().splitlines()[-1])
    count = int(result["count"])
    return count / max(1e-9, float(result["last"]) - t0), n - count


async def same_process(n: int, folder: str, limit: float) -> tuple[float, int]:
    dep = _deployment(folder)
    link = GroundLink(dep)
    renderer = Renderer(n)
    async with dep.running():
        await link.serve("127.0.0.1", 0)
        ground = RemoteGround(link.dictionary)
        ground.on_event(renderer)
        await ground.connect("127.0.0.1", link.port)
        await link.wait_connected(within=5)
        painter = asyncio.create_task(renderer.run())
        t0 = time.monotonic()
        await _emit(dep, n)
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(renderer.done.wait(), limit)
        painter.cancel()
        await asyncio.gather(painter, return_exceptions=True)
        await ground.close()
        await link.close()
    renderer.close()
    return renderer.count / max(1e-9, renderer.last - t0), n - renderer.count


async def baseline(n: int, folder: str) -> float:
    """Events per second rendered in-process (event logger -> subscriber -> rich), no link."""
    dep = _deployment(folder)
    renderer = Renderer(n)
    dep.on_event(renderer)
    async with dep.running():
        painter = asyncio.create_task(renderer.run())
        t0 = time.monotonic()
        await _emit(dep, n)
        await asyncio.wait_for(renderer.done.wait(), 60)
        painter.cancel()
        await asyncio.gather(painter, return_exceptions=True)
    renderer.close()
    return n / max(1e-9, renderer.last - t0)


class Rate:
    """One side's runs: calling it measures afresh; :meth:`latest` reads the last measurement."""

    def __init__(self, run: Callable[[], tuple[float, int]]) -> None:
        self.run = run
        self.rates: list[float] = []
        self.lost: list[int] = []

    def __call__(self) -> float:
        rate, lost = self.run()
        self.rates.append(rate)
        self.lost.append(lost)
        return rate

    def latest(self) -> float:
        return self.rates[-1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    add_reps_argument(parser)
    parser.add_argument("-n", "--events", type=int, default=20_000)
    parser.add_argument("--limit", type=float, default=60.0, help="seconds to wait for the events")
    parser.add_argument("--client", type=int, default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.client is not None:
        asyncio.run(_client(args.client, args.events, args.limit))
        return
    load_start = Load.now()
    n, limit = args.events, args.limit
    with tempfile.TemporaryDirectory() as folder:
        direct = Rate(lambda: (asyncio.run(baseline(n, folder)), 0))
        own = Rate(lambda: asyncio.run(separate_process(n, folder, limit)))
        joint = Rate(lambda: asyncio.run(same_process(n, folder, limit)))
        comparisons = compare(
            {
                "events_per_s": ("events/s", direct, own),
                "same_process_events_per_s": ("events/s", direct.latest, joint),
            },
            args.reps,
            progress=lambda line: print(line, flush=True),
        )
    print(f"events per run: {n}")
    print(f"lost, client in its own process:     {own.lost}")
    print(f"lost, client in the same process:    {joint.lost}")
    print_summary(
        "gds",
        comparisons,
        load_start,
        args.reps,
        events_per_s=round(comparisons["events_per_s"].ours),
        lost=max(own.lost),
        lost_runs={"own_process": own.lost, "same_process": joint.lost},
        events=n,
    )


if __name__ == "__main__":
    main()
