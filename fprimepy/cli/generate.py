"""``fprimepy generate SPEC --deployment DIR [--mode overwrite|append|clean]``."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "generate", help="generate a runnable deployment from a mission specification"
    )
    p.add_argument(
        "spec",
        nargs="?",
        help="mission project (.yaml), LTLMoP .spec, or a team file of several robots (not needed with --mode clean)",
    )
    p.add_argument("--deployment", "-d", required=True, metavar="DIR", help="the deployment folder")
    p.add_argument("--mode", choices=("overwrite", "append", "clean"), default="overwrite")
    p.add_argument("--title", help="the mission's name in the log (default: from the project name)")
    p.add_argument(
        "--autostart",
        type=float,
        default=None,
        metavar="SECONDS",
        help="start the robots this long after the deployment starts",
    )
    p.add_argument(
        "--no-verify", action="store_true", help="do not verify the synthesized strategy"
    )
    p.add_argument(
        "--nodes",
        action="store_true",
        help="also write distributed.yaml: each robot on its own node (process), services on 'ground'",
    )
    p.set_defaults(func=_generate)


def _generate(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.cli import EXIT_UNREALIZABLE
    from fprimepy.codegen import UnrealizableSpec, clean, generate, generate_team, is_team_file
    from fprimepy.codegen.generate import record_generated
    from fprimepy.errors import InputError

    console = Console(highlight=False)
    folder = Path(args.deployment)
    if args.mode == "clean":
        result = clean(folder)
        console.print(
            f"removed {len(result.removed)} generated file(s); kept user code: {', '.join(result.kept) or 'none'}"
        )
        return 0
    if args.spec is None:
        raise InputError("generate: a specification is needed (except with --mode clean)")
    try:
        if is_team_file(Path(args.spec)):
            results = generate_team(
                Path(args.spec),
                folder,
                autostart=args.autostart,
                verify=not args.no_verify,
                log=console.print,
            )
        else:
            results = [
                generate(
                    Path(args.spec),
                    folder,
                    mode=args.mode,
                    title=args.title,
                    autostart=args.autostart,
                    verify=not args.no_verify,
                    log=console.print,
                )
            ]
    except UnrealizableSpec as exc:
        Console(stderr=True, highlight=False).print(f"error: {exc}")
        Console(stderr=True).print(exc.diagnosis)
        return EXIT_UNREALIZABLE
    for result in results:
        console.print(
            f"mission {result.mission}: wrote {len(result.written)} file(s) into {folder}"
        )
        if result.kept:
            console.print(f"kept user code: {', '.join(result.kept)}")
    console.print(f"run it: fprimepy run {folder / 'topology.yaml'}")
    if args.nodes:
        from fprimepy.transport import assign_nodes

        split = folder / "distributed.yaml"
        nodes = assign_nodes(folder / "topology.yaml", split)
        record_generated(folder, [split.name, split.with_suffix(".nodes.yaml").name])
        names = sorted(set(nodes.values()))
        console.print(
            f"nodes {', '.join(names)}: fprimepy run {split} --node NAME (one process each)"
        )
    return 0
