"""The ground options of ``fprimepy run``: ``--gds HOST:PORT`` (a client of a ground system such as
fprime-gds, which listens), ``-a/--address`` and ``-p/--port`` (how ``fprime-gds --app`` launches an
application: ``<app> -p PORT -a ADDRESS``), ``--serve HOST:PORT`` (a server for ``fprimepy gds
--connect`` and ``fprimepy cmd``, which get the dictionary from it) and ``--framing fprime|ccsds``.
``--wait-ground`` starts the deployment only once the link is up (connected, or a first client
came): a ``--virtual-time`` run, which has no wall-clock moment to keep, is then seen by the ground
from its first event instead of running its course before anyone listens.

fprime-gds launches an ``--app`` as ``<app> -p PORT -a ADDRESS`` (with ``-d DEPLOYMENT_DIR`` when
not inside an F Prime project), so a two-line wrapper script makes a fprimepy deployment its app::

    #!/bin/sh
    exec fprimepy run topologies/ref.yaml --framing fprime "$@"
"""

from __future__ import annotations

import argparse
from collections.abc import Coroutine
from typing import Any, TypeVar

from fprimepy.errors import InputError

__all__ = ("add_ground_options", "add_token_option", "run_with_ground")

T = TypeVar("T")


def add_token_option(p: argparse.ArgumentParser | Any, *, server: bool = False) -> None:
    """``--token-file FILE``: the shared token of :mod:`fprimepy.gds.auth`."""
    p.add_argument(
        "--token-file",
        default=None,
        metavar="FILE",
        help=(
            "with --serve: take commands only from clients that prove they know the token in FILE"
            if server
            else "prove to the server that this client knows the token in FILE"
        )
        + " (default: $FPRIMEPY_TOKEN_FILE)",
    )


def add_ground_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("ground link")
    g.add_argument(
        "--gds", default=None, metavar="HOST:PORT", help="connect to a ground system (fprime-gds)"
    )
    g.add_argument("-a", "--address", default=None, metavar="HOST", help="ground system host")
    g.add_argument(
        "-p", "--port", type=int, default=None, metavar="PORT", help="ground system port"
    )
    g.add_argument(
        "--serve",
        default=None,
        metavar="HOST:PORT",
        help="accept ground clients (fprimepy gds|cmd|seq run --connect; they get the dictionary "
        "from it)",
    )
    g.add_argument(
        "--wait-ground",
        action="store_true",
        help="start the deployment only once the ground link is up (connected, or a first client "
        "came): with --virtual-time the ground then sees the run from its first event",
    )
    g.add_argument(
        "--framing",
        choices=("fprime", "ccsds"),
        default="fprime",
        help="ground framing (fprime-gds --framing-selection fprime | space-packet-space-data-link)",
    )
    add_token_option(g, server=True)


def _target(args: argparse.Namespace) -> tuple[str, int] | None:
    from fprimepy.gds.address import DEFAULT_HOST, parse_address

    target: tuple[str, int] | None = None
    if args.gds is not None:
        target = parse_address(args.gds, option="--gds")
    elif args.port is not None or args.address is not None:
        if args.port is None:
            raise InputError("-a/--address needs -p/--port")
        if not 0 < args.port < 65536:
            raise InputError(f"-p/--port must be 1 to 65535, not {args.port}")
        target = (args.address or DEFAULT_HOST, args.port)
    if target is not None and args.serve is not None:
        raise InputError("choose --gds (connect to a ground system) or --serve, not both")
    if args.serve is not None:
        parse_address(args.serve, option="--serve", listen=True)
    return target


async def run_with_ground(
    deployment: Any, args: argparse.Namespace, body: Coroutine[Any, Any, T], console: Any
) -> T:
    """Await ``body`` with the ground link the options ask for (none: just ``body``).

    Raises:
        InputError: for contradictory or malformed options (``body`` is then closed unrun).
    """
    from fprimepy.gds.address import parse_address
    from fprimepy.gds.auth import token_option
    from fprimepy.gds.link import GroundLink

    token: bytes | None = None
    try:
        target = _target(args)
        if args.serve is not None:
            token = token_option(args.token_file)
        elif args.token_file is not None:
            raise InputError("--token-file is for --serve (a ground system that listens has none)")
    except InputError:
        body.close()
        raise
    if target is None and args.serve is None:
        return await body

    def note(message: str) -> None:
        console.print(f"[dim]{message}[/dim]")

    link = GroundLink(deployment, framing=args.framing, note=note, token=token)
    wait = bool(getattr(args, "wait_ground", False))
    if target is not None:
        host, port = target
        console.print(
            f"[dim]ground link: connecting to {host}:{port} ({args.framing} framing)"
            + (", starting once connected" if wait else "")
            + "[/dim]"
        )
        return await link.run_with(body, mode="connect", host=host, port=port, wait_for_peer=wait)
    host, port = parse_address(args.serve, option="--serve", listen=True)

    def ready(lk: GroundLink) -> None:
        console.print(
            f"[dim]ground link: serving on {host}:{lk.port} ({args.framing} framing"
            + (", clients must prove the token" if token is not None else "")
            + ")"
            + (", starting when the first client connects" if wait else "")
            + "[/dim]"
        )

    return await link.run_with(
        body, mode="serve", host=host, port=port, on_ready=ready, wait_for_peer=wait
    )
