"""The distributed-deployment options of ``fprimepy run``: ``--node NAME`` runs only that node's
instances and carries every connection to another node over Zenoh; ``--zenoh-mode``,
``--zenoh-listen`` and ``--zenoh-connect`` override the node's entry in ``<topology>.nodes.yaml``.

A node's components start once its peers are present (or ``--zenoh-wait`` has passed) and its time
tags are on the time node's clock (the offset is measured); the node then prints what its log's
times are (:meth:`~fprimepy.transport.link.NodeLink.clock_note`).
"""

from __future__ import annotations

import argparse
from collections.abc import Awaitable, Callable
from typing import Any, TypeVar

from fprimepy.errors import InputError

__all__ = ("add_transport_options", "node_link", "node_options", "run_with_transport")

T = TypeVar("T")


def add_transport_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("distributed deployment (Zenoh)")
    g.add_argument(
        "--node",
        default=None,
        metavar="NAME",
        help="run only this node's instances of the topology",
    )
    g.add_argument(
        "--zenoh-mode",
        choices=("peer", "client", "router"),
        default=None,
        help="Zenoh session mode",
    )
    g.add_argument(
        "--zenoh-listen",
        action="append",
        default=[],
        metavar="ENDPOINT",
        help="listen here (tcp/127.0.0.1:7447; repeatable)",
    )
    g.add_argument(
        "--zenoh-connect",
        action="append",
        default=[],
        metavar="ENDPOINT",
        help="connect to this endpoint (repeatable)",
    )
    g.add_argument(
        "--zenoh-multicast",
        action="store_true",
        help="turn on multicast scouting (off by default: endpoints are explicit)",
    )
    g.add_argument(
        "--zenoh-timeout",
        type=float,
        default=None,
        metavar="SECONDS",
        help="reply timeout of sync calls to other nodes (default 2)",
    )
    g.add_argument(
        "--zenoh-wait",
        type=float,
        default=None,
        metavar="SECONDS",
        help="wait this long at start for the other nodes (default 10)",
    )


def node_link(topology: Any, args: argparse.Namespace, console: Any = None) -> Any:
    """The :class:`~fprimepy.transport.link.NodeLink` the options ask for, or ``None`` without --node.

    Raises:
        InputError: for an unknown node, a bad endpoint or a bad nodes file.
    """
    node = getattr(args, "node", None)
    zenoh_args = (args.zenoh_mode, args.zenoh_listen, args.zenoh_connect, args.zenoh_multicast)
    if node is None:
        if any(zenoh_args):
            raise InputError("the --zenoh-* options need --node NAME")
        return None
    if getattr(args, "virtual_time", False) or topology.spec.clock == "virtual":
        raise InputError(
            f"--node {node}: a virtual clock cannot be shared between processes; "
            "run a distributed deployment in real time"
        )
    for value, option in (
        (args.zenoh_timeout, "--zenoh-timeout"),
        (args.zenoh_wait, "--zenoh-wait"),
    ):
        if value is not None and value < 0:
            raise InputError(f"{option} must not be negative, not {value}")
    from fprimepy.transport.config import nodes_file_path, read_nodes_file, with_command_line
    from fprimepy.transport.link import NodeLink
    from fprimepy.transport.partition import plan_node

    plan = plan_node(topology, node)
    nodes = read_nodes_file(nodes_file_path(topology.source))
    config = with_command_line(
        nodes.node(node),
        mode=args.zenoh_mode,
        listen=args.zenoh_listen,
        connect=args.zenoh_connect,
        multicast=args.zenoh_multicast,
        timeout=args.zenoh_timeout,
        wait=args.zenoh_wait,
    )

    def status(text: str) -> None:
        if console is not None:
            console.print(f"[dim]{text}[/dim]")

    return NodeLink(topology, plan, config, offline=nodes.offline, on_status=status)


def node_options(topology: Any, args: argparse.Namespace, console: Any = None) -> dict[str, Any]:
    """Keywords for :class:`~fprimepy.topology.Deployment`: ``{}`` without --node, else
    ``instances=`` (this node's) and ``connector=`` (the link's proxies)."""
    link = node_link(topology, args, console)
    if link is None:
        return {}
    return {"instances": link.plan.instances, "connector": link.attach}


async def run_with_transport(
    deployment: Any,
    args: argparse.Namespace,
    body: Callable[[], Awaitable[T]],
    console: Any = None,
) -> T:
    """Await ``body()`` with the node's link open (without --node: just ``body()``).

    ``body`` is called only once the link is open, so nothing is left un-awaited when it cannot
    open (a busy port, say).
    """
    from fprimepy.transport.link import link_of

    link = link_of(deployment)
    if link is None:
        return await body()
    async with link:
        if link.plan.peers and not await link.wait_for_peers():
            missing = [p for p in link.plan.peers if not link.present.get(p, False)]
            if console is not None:
                console.print(
                    f"[yellow]transport: starting without node(s) {', '.join(missing)} "
                    f"(not present after {link.config.wait:g} s)[/yellow]"
                )
        # the components start once this node's time tags are on the time node's clock
        await link.wait_for_time()
        if console is not None:
            console.print(f"[dim]{link.clock_note()}[/dim]")
        return await body()
