"""``fprimepy dict TOPOLOGY -o dict.json``: write F Prime's JSON dictionary (fprime-gds loads it)."""

from __future__ import annotations

import argparse

from fprimepy.cli._import_path import add_import_path_option

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "dict",
        help="write the deployment's F Prime JSON dictionary",
        description="Write the deployment's dictionary in F Prime's JSON format (commands, events, channels, parameters, types, with the ids and opcodes the runtime uses), for fprime-gds, fprime-cli and fprimepy's own ground tools.",
    )
    p.add_argument("topology", help="topology YAML file")
    add_import_path_option(p)
    p.add_argument(
        "-o",
        "--output",
        default=None,
        metavar="FILE",
        help="where to write it (default: <Topology>TopologyDictionary.json)",
    )
    p.set_defaults(func=_dict)


def _dict(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.gds.dictionary import Dictionary
    from fprimepy.topology import load_topology

    dictionary = Dictionary.from_topology(load_topology(args.topology))
    output = args.output or f"{dictionary.name}TopologyDictionary.json"
    dictionary.write(output)
    Console(highlight=False, soft_wrap=True).print(
        f"wrote {output}: {len(dictionary.commands)} commands, {len(dictionary.events)} events, "
        f"{len(dictionary.channels)} channels, {len(dictionary.params)} parameters"
    )
    return 0
