"""``fprimepy run TOPOLOGY``: run a deployment, printing its events, until Ctrl-C, SIGTERM or --duration."""

from __future__ import annotations

import argparse
import asyncio
import inspect
import signal
from pathlib import Path
from typing import Any

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("run", help="run a deployment")
    p.add_argument("topology", help="topology YAML file")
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
        help="run on a virtual clock, as fast as possible (simulations)",
    )
    p.add_argument("--quiet", action="store_true", help="do not print events")
    from fprimepy.gds.runoptions import add_ground_options

    add_ground_options(p)
    from fprimepy.transport.runoptions import add_transport_options

    add_transport_options(p)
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

    from fprimepy.console import event_text
    from fprimepy.core.clock import VirtualClock
    from fprimepy.core.fw import EventRecord
    from fprimepy.errors import InputError
    from fprimepy.topology import Deployment, load_topology

    if args.duration is not None and args.duration < 0:
        raise InputError(f"--duration must not be negative, not {args.duration}")
    topology = load_topology(args.topology)
    console = Console(highlight=False, soft_wrap=True)
    from fprimepy.transport.runoptions import node_options, run_with_transport

    async def main() -> None:
        clock = VirtualClock(autojump=True) if args.virtual_time else None
        deployment = Deployment(
            topology,
            clock=clock,
            overrides=log_dir_overrides(topology, args.log_dir),
            **node_options(topology, args, console),
        )
        if not args.quiet:

            def show(record: EventRecord) -> None:
                console.print(event_text(record))

            deployment.on_event(show)
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, deployment.stop)
        from fprimepy.gds.runoptions import run_with_ground

        try:
            await run_with_transport(
                deployment,
                args,
                lambda: run_with_ground(deployment, args, deployment.run(args.duration), console),
                console,
            )
        finally:
            for sig in (signal.SIGINT, signal.SIGTERM):
                loop.remove_signal_handler(sig)

    try:
        asyncio.run(main())
    except* InputError as group:
        raise group.exceptions[0] from None
    console.print(f"[dim]deployment {topology.name} stopped cleanly[/dim]")
    return 0
