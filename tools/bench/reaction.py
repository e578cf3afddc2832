"""Reaction time of a generated deployment: from an environment change to the first action command.

Generates the ResCap deployment, runs it on the real clock, and toggles ``enemy`` many times; for each
change it measures the time from the EnvManager's broadcast to the executor's first command to an
action or to Move. The thesis's design polls every 0.5 s, so it reacts up to one cycle late.

Prints, as its last line, ``{"bench": "reaction", "median_ms": M, "p99_ms": P}`` (target M < 5).
"""

from __future__ import annotations

import asyncio
import json
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fprimepy.codegen import generate  # noqa: E402
from fprimepy.topology import Deployment, load_topology  # noqa: E402

CHANGES = 200


async def measure(folder: Path) -> list[float]:
    dep = Deployment(
        load_topology(folder / "topology.yaml"),
        overrides={
            "resCapStart": {"duration": 0.0},
            "resCapMove": {"travel_time": 30.0, "stay_time": 30.0},
        },
    )
    executor, env = dep["resCapExecutor"], dep["envManager"]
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
        await first_state.wait()
        value = False
        for _ in range(CHANGES):
            value = not value
            pending["t0"] = time.perf_counter()
            env.set_sensor("enemy", value)  # type: ignore[attr-defined]
            for _ in range(100):
                if "t0" not in pending:
                    break
                await asyncio.sleep(0.001)
            pending.pop("t0", None)
            await asyncio.sleep(0.005)
    return delays


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "rescap"
        generate(ROOT / "specs" / "rescap" / "rescap.yaml", folder, title="ResCap", verify=False)
        delays = asyncio.run(measure(folder))
    if not delays:
        raise SystemExit("no action command followed an environment change")
    ms = sorted(d * 1000 for d in delays)
    median = statistics.median(ms)
    p99 = ms[min(len(ms) - 1, int(0.99 * len(ms)))]
    print(f"{len(ms)} of {CHANGES} environment changes led to an action command")
    print(f"reaction: median {median:.3f} ms, p99 {p99:.3f} ms (the thesis's poll: up to 500 ms)")
    print(json.dumps({"bench": "reaction", "median_ms": round(median, 3), "p99_ms": round(p99, 3)}))


if __name__ == "__main__":
    main()
