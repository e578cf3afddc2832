"""``fprimepy run TOPOLOGY``: run a deployment, printing its events, until Ctrl-C, SIGTERM or --duration.

A deployment whose robots are the built-in simulator's (``fprimepy generate --nodes``) gets its
simulated world here, and the node that runs ``envManager`` plays the scenario's timeline (see
:mod:`fprimepy.sim.live`).

On Ctrl-C, SIGTERM or the end of ``--duration`` the deployment stops within :data:`STOP_WITHIN`
seconds whatever is queued: a ground link stops taking commands at once, the queues drain for at
most that long, and what is still queued then is dropped, with a line on stderr saying how much.
"""

from __future__ import annotations

import argparse
import asyncio
import inspect
import signal
import time
from pathlib import Path
from typing import Any

from fprimepy.cli._import_path import add_import_path_option

__all__ = ("STOP_WITHIN", "register")

STOP_WITHIN = 1.0
"""Seconds the queues may take to drain when the deployment stops (then what is left is dropped)."""


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "run",
        help="run a deployment",
        description="Run a topology on the asyncio runtime until --duration, Ctrl-C or SIGTERM: on the wall clock, or on a virtual clock as fast as possible (--virtual-time); optionally with a ground link (--gds, --serve), as one node of a distributed deployment (--node), or in the built-in simulator (--scenario).",
    )
    p.add_argument("topology", help="topology YAML file")
    add_import_path_option(p)
    p.add_argument(
        "--duration", type=float, default=None, metavar="SECONDS", help="stop after this long"
    )
    p.add_argument(
        "--log-dir",
        default=None,
        metavar="DIR",
        help="write events and telemetry (JSON lines) here",
    )
    p.add_argument(
        "--virtual-time",
        action="store_true",
        help="run on a virtual clock, as fast as possible (simulations); its time tags start at "
        "the wall-clock time of the start",
    )
    p.add_argument("--quiet", action="store_true", help="do not print events")
    from fprimepy.cli._ground_options import add_ground_options

    add_ground_options(p)
    from fprimepy.cli._transport_options import add_transport_options

    add_transport_options(p)
    from fprimepy.cli._simulation_options import add_simulation_options

    add_simulation_options(p)
    p.set_defaults(func=_run)


def log_dir_overrides(topology: Any, log_dir: str | None) -> dict[str, dict[str, Any]]:
    """Give ``log_dir`` to every instance whose class takes one."""
    if log_dir is None:
        return {}
    overrides: dict[str, dict[str, Any]] = {}
    for name, cls in topology.classes.items():
        if "log_dir" in inspect.signature(cls.__init__).parameters:
            overrides[name] = {"log_dir": str(Path(log_dir))}
    return overrides


def _run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.core.clock import VirtualClock
    from fprimepy.core.fw import EventRecord
    from fprimepy.errors import InputError
    from fprimepy.gds.records import event_text
    from fprimepy.topology import Deployment, load_topology

    if args.duration is not None and args.duration < 0:
        raise InputError(f"--duration must not be negative, not {args.duration}")
    topology = load_topology(args.topology)
    console = Console(highlight=False, soft_wrap=True)
    from fprimepy.cli._simulation_options import (
        autostart_overrides,
        run_with_simulation,
        simulation_of,
        start_hint,
    )
    from fprimepy.cli._transport_options import node_options, run_with_transport

    async def main() -> None:
        # virtual second 0 is the wall-clock time now, so fprime-gds shows readable time tags
        virtual = args.virtual_time or topology.spec.clock == "virtual"
        clock = VirtualClock(autojump=True, epoch=time.time()) if virtual else None
        on_node = node_options(topology, args, console)
        # the built-in simulator's world for the simulated components this process runs
        live = simulation_of(topology, args, on_node.get("instances"))
        overrides = log_dir_overrides(topology, args.log_dir)
        for name, values in [
            *autostart_overrides(topology, args.autostart).items(),
            *(live.overrides.items() if live is not None else ()),
        ]:
            overrides[name] = {**overrides.get(name, {}), **values}
        deployment = Deployment(
            topology, clock=clock, overrides=overrides, drain_within=STOP_WITHIN, **on_node
        )
        stopped.append(deployment)
        for line in live.describe() if live is not None else ():
            console.print(f"[dim]{line}[/dim]")
        hint = start_hint(deployment)
        if hint is not None:
            console.print(f"[yellow]{hint}[/yellow]")
        if not args.quiet:

            def show(record: EventRecord) -> None:
                console.print(event_text(record))

            deployment.on_event(show)
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, deployment.stop)
        from fprimepy.cli._ground_options import run_with_ground

        try:
            await run_with_transport(
                deployment,
                args,
                lambda: run_with_ground(
                    deployment,
                    args,
                    run_with_simulation(
                        deployment, live, args.duration, lambda m: console.print(f"[dim]{m}[/dim]")
                    ),
                    console,
                ),
                console,
            )
        finally:
            for sig in (signal.SIGINT, signal.SIGTERM):
                loop.remove_signal_handler(sig)

    stopped: list[Deployment] = []
    try:
        asyncio.run(main())
    except* InputError as group:
        raise group.exceptions[0] from None
    finally:
        dropped = stopped[0].dropped_at_stop if stopped else 0
        if dropped:
            Console(stderr=True, highlight=False).print(
                f"deployment {topology.name}: {dropped} queued messages dropped "
                f"(still queued {STOP_WITHIN:g} s after stopping began)"
            )
    console.print(f"[dim]deployment {topology.name} stopped cleanly[/dim]")
    return 0
