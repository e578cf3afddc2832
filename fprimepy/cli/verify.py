"""``fprimepy verify``: check a strategy automaton against its specification, independently of the
solver that produced it."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from fprimepy.errors import InputError, Location

if TYPE_CHECKING:
    from fprimepy.logic import GR1Game

__all__ = ("register",)

EXIT_OK = 0
EXIT_WRONG = 1


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "verify",
        help="check a strategy (.aut, .json or a symbolic .bdd.json) against a specification",
        description=(
            "Model-check a strategy automaton against a GR(1) specification: initial states, "
            "a successor for every allowed environment move, the system's safety, and its goals. "
            "Exit 0 when the strategy is correct, 1 when it is wrong, 2 on bad input."
        ),
    )
    p.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="SPEC STRATEGY (SPEC: a specification .spec or .yaml, a .slugsin or a .json game), "
        "or only STRATEGY with --slugsin",
    )
    p.add_argument("--slugsin", metavar="FILE", help="read the game from this .slugsin file")
    p.add_argument(
        "--semantics",
        choices=("standard", "robotics"),
        default=None,
        help="initial-state semantics: standard (slugs's default) or robotics (LTLMoP's)",
    )
    p.add_argument(
        "--limit",
        type=int,
        default=None,
        metavar="N",
        help="the most valuations one enumeration may visit (default 2^20)",
    )
    p.set_defaults(func=_handle)


def _load_game(path: Path) -> GR1Game:
    if not path.is_file():
        raise InputError("no such specification file", Location(str(path)))
    suffix = path.suffix.lower()
    if suffix == ".slugsin":
        from fprimepy.formats.slugsin import read_slugsin

        return read_slugsin(path)
    if suffix == ".json":
        from fprimepy.formats.json_game import read_game_json

        return read_game_json(path)
    from fprimepy.spec import compile_path

    return compile_path(str(path)).game


def _handle(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.cli._semantics import semantics_for
    from fprimepy.formats import read_strategy
    from fprimepy.logic import SymbolicAutomaton
    from fprimepy.verify import DEFAULT_LIMIT, verify, verify_symbolic

    files = [Path(f) for f in args.files]
    if args.slugsin is not None:
        if len(files) != 1:
            raise InputError("with --slugsin, give only the STRATEGY file")
        game = _load_game(Path(args.slugsin))
    else:
        if len(files) != 2:
            raise InputError("give SPEC and STRATEGY (or --slugsin FILE STRATEGY)")
        game = _load_game(files[0])
    strategy = files[-1]
    aut = read_strategy(strategy, env_vars=game.env_vars, region_encoding=game.region_encoding)
    args.semantics = semantics_for(args.semantics, None if args.slugsin else files[0])
    if isinstance(aut, SymbolicAutomaton):
        report = verify_symbolic(game, aut, semantics=args.semantics)
        Console(highlight=False, soft_wrap=True).print(report)
        return EXIT_OK if report.ok else EXIT_WRONG
    if aut.meta.get("kind") == "counterstrategy":
        raise InputError(
            "this is an environment counterstrategy (ranks '(i,j)'), not a strategy",
            Location(str(strategy)),
        )
    limit = DEFAULT_LIMIT if args.limit is None else args.limit
    if limit < 1:
        raise InputError(f"--limit must be positive, not {limit}")
    report = verify(game, aut, semantics=args.semantics, limit=limit)
    Console(highlight=False, soft_wrap=True).print(report)
    return EXIT_OK if report.ok else EXIT_WRONG
