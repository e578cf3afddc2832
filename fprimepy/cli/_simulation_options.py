"""The simulator's options of ``fprimepy run``: ``--scenario FILE``, ``--no-timeline`` and
``--autostart SECONDS`` (see :mod:`fprimepy.sim.live` for what a run with the simulator does).
"""

from __future__ import annotations

import argparse
import inspect
from collections.abc import Callable, Collection
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fprimepy.errors import InputError

if TYPE_CHECKING:
    from fprimepy.sim.live import LiveSimulation
    from fprimepy.topology import Deployment
    from fprimepy.topology.build import Topology

__all__ = (
    "add_simulation_options",
    "autostart_overrides",
    "run_with_simulation",
    "simulation_of",
    "start_hint",
)


def add_simulation_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("built-in simulator (a deployment generated with --nodes)")
    g.add_argument(
        "--scenario",
        default=None,
        metavar="FILE",
        help="the simulated robots' vehicles and the environment's timeline (default: "
        "scenario.yaml beside the topology, which `fprimepy generate --nodes` writes)",
    )
    g.add_argument(
        "--no-timeline",
        action="store_true",
        help="do not play the scenario's environment changes (set them with envManager.SET_ENV)",
    )
    g.add_argument(
        "--autostart",
        type=float,
        default=None,
        metavar="SECONDS",
        help="start the robots (simManager) this long after the deployment starts, "
        "whatever the topology says",
    )


def autostart_overrides(topology: Topology, seconds: float | None) -> dict[str, dict[str, Any]]:
    """Give ``autostart`` to every instance whose class takes one (the ``simManager``).

    Raises:
        InputError: for a negative delay.
    """
    if seconds is None:
        return {}
    if seconds < 0:
        raise InputError(f"--autostart must not be negative, not {seconds}")
    return {
        name: {"autostart": seconds}
        for name, cls in topology.classes.items()
        if "autostart" in inspect.signature(cls.__init__).parameters
    }


def start_hint(deployment: Deployment) -> str | None:
    """How to start the robots when nothing will: a local ``simManager`` without an autostart."""
    manager = deployment.instances.get("simManager")
    if manager is None or getattr(manager, "autostart", None) is not None:
        return None
    return (
        "the robots wait for simManager.START: run with --autostart SECONDS (or generate with "
        "it), or serve a ground link (--serve 127.0.0.1:50050) and send it: "
        "fprimepy cmd --connect 127.0.0.1:50050 simManager.START"
    )


def simulation_of(
    topology: Topology, args: argparse.Namespace, instances: Collection[str] | None
) -> LiveSimulation | None:
    """The simulator's part of this run (``None`` if it has none; see
    :func:`~fprimepy.sim.live.live_simulation`).

    Raises:
        InputError: a bad scenario, or simulated components outside a generated deployment.
    """
    from fprimepy.sim.live import live_simulation

    scenario = getattr(args, "scenario", None)
    log_dir = getattr(args, "log_dir", None)
    return live_simulation(
        topology,
        instances=instances,
        scenario=Path(scenario) if scenario else None,
        out=Path(log_dir) if log_dir else None,
        timeline=not getattr(args, "no_timeline", False),
    )


async def run_with_simulation(
    deployment: Deployment,
    live: LiveSimulation | None,
    duration: float | None,
    log: Callable[[str], None] = lambda _: None,
) -> None:
    """Run ``deployment`` (``duration`` seconds, or until stopped), playing the scenario's
    timeline alongside when this node plays it."""
    if live is None or not live.plays:
        await deployment.run(duration)
        return

    async def play() -> None:
        try:
            await live.play(deployment, log)
        except Exception as exc:  # the run goes on without its timeline, and says why
            log(f"scenario: stopped playing: {type(exc).__name__}: {exc}")

    async with deployment.running():
        deployment.spawn(play(), name="scenario")
        await deployment.until_stopped(duration)
