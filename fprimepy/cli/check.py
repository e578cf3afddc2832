"""``fprimepy check TOPOLOGY``: validate a topology and print its summary."""

from __future__ import annotations

import argparse

from fprimepy.cli._import_path import add_import_path_option

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "check",
        help="validate a topology file and print a summary",
        description="Load a topology, check it as the runtime would (classes, ids, ports and their types, connections, patterns) and print its instances and connections. Nothing runs. Exit 2 with file:line:col on the first error.",
    )
    p.add_argument("topology", help="topology YAML file")
    add_import_path_option(p)
    p.set_defaults(func=_check)


def _check(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.topology import load_topology

    topology = load_topology(args.topology)
    Console(highlight=False).print(topology)
    return 0
