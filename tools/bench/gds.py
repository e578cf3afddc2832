"""Benchmark: events carried from a deployment over the ground link to a console-side client.

The deployment (``topologies/ref.yaml``, its clock stopped so nothing else runs) serves the ground
link on 127.0.0.1; a :class:`~fprimepy.gds.ground.RemoteGround` connects over loopback TCP,
deframes and decodes every event and renders it as the console does (rich, to a null console).
``N`` events are emitted by the dispatcher's ``NoOpReceived``; the run ends when all have arrived
(or after a time limit). Baseline: the same events rendered in-process, without the link.

Last line: ``{"bench": "gds", "events_per_s": E, "lost": L}``.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from rich.console import Console  # noqa: E402
from rich.text import Text  # noqa: E402

from fprimepy import EventRecord, VirtualClock  # noqa: E402
from fprimepy.console import event_text  # noqa: E402
from fprimepy.gds.ground import RemoteGround  # noqa: E402
from fprimepy.gds.link import GroundLink  # noqa: E402
from fprimepy.topology import Deployment, load_topology  # noqa: E402

BATCH = 500


def _deployment(folder: str) -> Deployment:
    return Deployment(
        load_topology(ROOT / "topologies" / "ref.yaml"),
        clock=VirtualClock(),
        overrides={"prmDb": {"path": str(Path(folder) / "params.dat")}},
    )


async def _emit(dep: Deployment, n: int) -> None:
    noop = dep["cmdDisp"].NoOpReceived  # type: ignore[attr-defined]
    for start in range(0, n, BATCH):
        for _ in range(min(BATCH, n - start)):
            noop()
        await asyncio.sleep(0)


class Renderer:
    """Renders events as a console does: as they arrive, each batch in one repaint."""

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
            self.sink.print(Text("\n").join(batch))
            self.count += len(batch)
            if self.count >= self.n:
                self.done.set()

    def close(self) -> None:
        self.sink.file.close()


async def over_the_link(n: int, folder: str, limit: float) -> tuple[float, int]:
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
        t0 = time.perf_counter()
        await _emit(dep, n)
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(renderer.done.wait(), limit)
        elapsed = time.perf_counter() - t0
        painter.cancel()
        await asyncio.gather(painter, return_exceptions=True)
        await ground.close()
        await link.close()
    renderer.close()
    return renderer.count / elapsed, n - renderer.count


async def baseline(n: int, folder: str) -> float:
    """Events per second rendered in-process (event logger -> subscriber -> rich), no link."""
    dep = _deployment(folder)
    renderer = Renderer(n)
    dep.on_event(renderer)
    async with dep.running():
        painter = asyncio.create_task(renderer.run())
        t0 = time.perf_counter()
        await _emit(dep, n)
        await asyncio.wait_for(renderer.done.wait(), 60)
        elapsed = time.perf_counter() - t0
        painter.cancel()
        await asyncio.gather(painter, return_exceptions=True)
    renderer.close()
    return n / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("-n", "--events", type=int, default=50_000)
    parser.add_argument("--limit", type=float, default=60.0, help="seconds to wait for the events")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        direct = asyncio.run(baseline(args.events, folder))
        rate, lost = asyncio.run(over_the_link(args.events, folder, args.limit))
    print(f"events: {args.events}")
    print(f"baseline (in-process, rendered): {direct:,.0f} events/s")
    print(f"over the ground link (loopback TCP, decoded, rendered): {rate:,.0f} events/s")
    print(f"link / baseline: {rate / direct:.2f}")
    print(json.dumps({"bench": "gds", "events_per_s": round(rate), "lost": lost}))


if __name__ == "__main__":
    main()
