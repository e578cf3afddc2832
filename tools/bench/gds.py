"""Benchmark: events carried from a deployment over the ground link to a console-side client.

The deployment (``topologies/ref.yaml``, its clock stopped so nothing else runs) serves the ground
link on 127.0.0.1. A console-side client (a :class:`~fprimepy.gds.ground.RemoteGround`, in its own
process as ``fprimepy gds --connect`` is) connects over loopback TCP, deframes and decodes every
event and renders it as the console does: rich, each batch that arrives in one repaint, to a null
console. ``N`` events are emitted by the dispatcher's ``NoOpReceived``; the run ends when all have
arrived (or after ``--limit`` seconds: the rest count as lost).

For comparison (same process, same clock): the events rendered in-process without the link, and
the link with the client in the deployment's own process and event loop.

Last line: ``{"bench": "gds", "events_per_s": E, "lost": L}`` (the client in its own process).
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
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from rich.console import Console  # noqa: E402
from rich.text import Text  # noqa: E402

from fprimepy import EventRecord, VirtualClock  # noqa: E402
from fprimepy.gds.dictionary import Dictionary  # noqa: E402
from fprimepy.gds.ground import RemoteGround  # noqa: E402
from fprimepy.gds.link import GroundLink  # noqa: E402
from fprimepy.gds.records import event_text  # noqa: E402
from fprimepy.topology import Deployment, load_topology  # noqa: E402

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("-n", "--events", type=int, default=50_000)
    parser.add_argument("--limit", type=float, default=60.0, help="seconds to wait for the events")
    parser.add_argument("--client", type=int, default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.client is not None:
        asyncio.run(_client(args.client, args.events, args.limit))
        return
    with tempfile.TemporaryDirectory() as folder:
        direct = asyncio.run(baseline(args.events, folder))
        joint, joint_lost = asyncio.run(same_process(args.events, folder, args.limit))
        rate, lost = asyncio.run(separate_process(args.events, folder, args.limit))
    print(f"events: {args.events}")
    print(f"baseline, rendered in-process without the link: {direct:,.0f} events/s")
    print(
        f"link, client in the same process and loop:      {joint:,.0f} events/s, lost {joint_lost}"
    )
    print(f"link, client in its own process:                {rate:,.0f} events/s, lost {lost}")
    print(f"link (own process) / baseline: {rate / direct:.2f}")
    print(json.dumps({"bench": "gds", "events_per_s": round(rate), "lost": lost}))


if __name__ == "__main__":
    main()
