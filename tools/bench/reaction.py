"""Reaction time: from an environment change to the first action command, against two baselines.

    .venv/bin/python tools/bench/reaction.py [--reps N] [--changes N] [--poll-changes N]

Every side toggles the sensor ``enemy`` and measures, for each change, the time from just before
the sensor is set to the moment the action callback is entered (``time.perf_counter``). All three
run in this process, each in its own ``asyncio.run``, interleaved by ``harness.compare``:

* ours: the generated ResCap deployment on the real clock; ``envManager.set_sensor`` broadcasts
  the change and the executor's first command to an action or to Move is the reaction
  (``--changes`` changes per repetition, default 200);
* polling (the thesis's executor, section 3.3): a task that every 0.5 s (a fixed cycle, no drift)
  reads the sensor and calls the action callback when it changed. Real time, not virtual: after
  each reaction the bench waits a uniformly random fraction of the cycle (seeded) before the next
  change, so every change falls at a random phase of the cycle and its delay is uniform in
  0..500 ms; each change costs one cycle, so ``--poll-changes`` (default 20, 10 s) is fewer than
  ours's changes. Its p99 over 20 changes is close to its maximum, slightly under the true p99
  of 495 ms, which makes ``p99_ms``'s ratio less favourable to ours, not more;
* bare callback (the floor): the sensor setter schedules the action callback with
  ``loop.call_soon``; same number of changes as ours, same waiting between them.

Figures (``ratio`` = ours / baseline of the medians over the repetitions; below 1 is faster):

* ``median_ms``: median delay, ours against polling (the thesis: one cycle late, 250 ms on
  average; target ours < 5 ms);
* ``p99_ms``: 99th percentile, ours against polling (from the same runs as ``median_ms``);
* ``median_vs_callback``: median delay, ours against the bare callback: what the deployment's
  ports, queues and strategy look-up cost above an asyncio callback (ours is the same run as in
  ``median_ms``).

The last line is the JSON summary; ``median_ms`` and ``p99_ms`` are also top-level keys (ours).
"""

from __future__ import annotations

import argparse
import asyncio
import random
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from harness import ROOT, Load, add_reps_argument, compare, print_summary

sys.path.insert(0, str(ROOT))

from fprimepy.codegen import generate
from fprimepy.topology import Deployment, load_topology

CHANGES = 200
POLL_CHANGES = 20
POLL_PERIOD = 0.5
SEED = 20220523


def p99(ms: list[float]) -> float:
    ordered = sorted(ms)
    return ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))]


async def _drive(
    set_value: Callable[[bool], None], pending: dict[str, float], changes: int
) -> None:
    """Toggle the sensor ``changes`` times; wait up to 100 ms for each reaction, then 5 ms."""
    value = False
    for _ in range(changes):
        value = not value
        pending["t0"] = time.perf_counter()
        set_value(value)
        for _ in range(100):
            if "t0" not in pending:
                break
            await asyncio.sleep(0.001)
        pending.pop("t0", None)
        await asyncio.sleep(0.005)


async def executor_reaction(
    folder: Path, robot: str, sensor: str, changes: int, *, within: float | None = None
) -> list[float]:
    """The generated deployment in ``folder``: seconds from ``envManager.set_sensor(sensor)`` to
    the first start or stop command of ``<robot>Executor`` (to an action or to Move), for each of
    ``changes`` toggles (``within``: seconds to wait for the first transition; ``None``: no
    bound)."""
    dep = Deployment(
        load_topology(folder / "topology.yaml"),
        overrides={
            f"{robot}Start": {"duration": 0.0},
            f"{robot}Move": {"travel_time": 30.0, "stay_time": 30.0},
        },
    )
    executor, env = dep[f"{robot}Executor"], dep["envManager"]
    pending: dict[str, float] = {}
    delays: list[float] = []

    def timed(target: Callable[..., Any]) -> Callable[..., Any]:
        def call(*args: Any) -> Any:
            if args and args[0] in (0, 2) and "t0" in pending:  # a start or a stop command
                delays.append(time.perf_counter() - pending.pop("t0"))
            return target(*args)

        return call

    for port in ("actOut", "moveOut"):
        for i, target in enumerate(executor._targets[port]):
            if target is not None:
                executor.connect_output(port, i, timed(target))
    first_state = asyncio.Event()
    dep.on_event(lambda record: first_state.set() if record.name == "SHOW_TRANSITION" else None)
    async with dep.running():
        await dep.command("simManager.START")
        await asyncio.wait_for(first_state.wait(), within)
        await _drive(lambda v: env.set_sensor(sensor, v), pending, changes)  # type: ignore[attr-defined]
    return delays


async def ours(folder: Path, changes: int) -> list[float]:
    """The generated ResCap deployment: seconds from the ``enemy`` sensor's change to the
    executor's first command."""
    return await executor_reaction(folder, "resCap", "enemy", changes)


async def polling(changes: int, period: float, seed: int) -> list[float]:
    """The thesis's executor: read the sensor every ``period`` seconds, act when it changed."""
    loop = asyncio.get_running_loop()
    rng = random.Random(seed)
    sensors = {"enemy": False}
    pending: dict[str, float] = {}
    delays: list[float] = []
    acted = asyncio.Event()

    def action(value: bool) -> None:
        if "t0" in pending:
            delays.append(time.perf_counter() - pending.pop("t0"))
        acted.set()

    async def executor() -> None:
        last = sensors["enemy"]
        tick = loop.time()
        while True:
            tick += period
            await asyncio.sleep(max(0.0, tick - loop.time()))
            value = sensors["enemy"]
            if value != last:
                last = value
                action(value)

    task = asyncio.create_task(executor())
    await asyncio.sleep(0)  # the executor's cycle has started
    value = False
    try:
        for _ in range(changes):
            # just after a poll (or the start): change at a uniformly random phase of the cycle
            await asyncio.sleep(rng.uniform(0.0, period))
            value = not value
            acted.clear()
            pending["t0"] = time.perf_counter()
            sensors["enemy"] = value
            await asyncio.wait_for(acted.wait(), 2 * period)
    finally:
        task.cancel()
        await asyncio.gather(task, return_exceptions=True)
    return delays


async def callback(changes: int) -> list[float]:
    """The floor: the sensor setter schedules the action callback with ``loop.call_soon``."""
    loop = asyncio.get_running_loop()
    sensors = {"enemy": False}
    pending: dict[str, float] = {}
    delays: list[float] = []

    def action(value: bool) -> None:
        if "t0" in pending:
            delays.append(time.perf_counter() - pending.pop("t0"))

    def set_sensor(value: bool) -> None:
        sensors["enemy"] = value
        loop.call_soon(action, value)

    await _drive(set_sensor, pending, changes)
    return delays


class Side:
    """One side's runs: :meth:`median` measures afresh, :meth:`p99` and :meth:`last_median` read the
    run :meth:`median` made last (so each repetition measures each side once)."""

    def __init__(self, name: str, expected: int, measure: Callable[[], list[float]]) -> None:
        self.name, self.expected, self.measure = name, expected, measure
        self.last: list[float] = []
        self.answered: list[int] = []

    def median(self) -> float:
        self.last = [d * 1000 for d in self.measure()]
        self.answered.append(len(self.last))
        if not self.last:
            raise SystemExit(f"{self.name}: no action followed an environment change")
        return statistics.median(self.last)

    def p99(self) -> float:
        return p99(self.last)

    def last_median(self) -> float:
        return statistics.median(self.last)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    add_reps_argument(parser)
    parser.add_argument("--changes", type=int, default=CHANGES, help="ours's and the callback's")
    parser.add_argument("--poll-changes", type=int, default=POLL_CHANGES, help="the polling's")
    args = parser.parse_args()
    load_start = Load.now()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "rescap"
        generate(ROOT / "specs" / "rescap" / "rescap.yaml", folder, title="ResCap", verify=False)
        seeds = iter(range(SEED, SEED + 1000))
        mine = Side("ours", args.changes, lambda: asyncio.run(ours(folder, args.changes)))
        poll = Side(
            "polling",
            args.poll_changes,
            lambda: asyncio.run(polling(args.poll_changes, POLL_PERIOD, next(seeds))),
        )
        bare = Side("callback", args.changes, lambda: asyncio.run(callback(args.changes)))
        comparisons = compare(
            {
                "median_ms": ("ms", poll.median, mine.median),
                "p99_ms": ("ms", poll.p99, mine.p99),
                "median_vs_callback": ("ms", bare.median, mine.last_median),
            },
            args.reps,
            progress=lambda line: print(line, flush=True),
        )
    for side in (mine, poll, bare):
        print(
            f"{side.name}: {', '.join(map(str, side.answered))} of {side.expected} changes "
            "led to an action, per repetition"
        )
    print_summary(
        "reaction",
        comparisons,
        load_start,
        args.reps,
        median_ms=round(comparisons["median_ms"].ours, 3),
        p99_ms=round(comparisons["p99_ms"].ours, 3),
        changes={"ours": args.changes, "polling": args.poll_changes, "callback": args.changes},
        answered={s.name: s.answered for s in (mine, poll, bare)},
        poll_period_s=POLL_PERIOD,
    )


if __name__ == "__main__":
    main()
