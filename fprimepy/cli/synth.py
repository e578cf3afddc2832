"""``fprimepy synth``: decide a specification and write its strategy automaton.

    fprimepy synth SPEC [-o strategy.aut] [--format aut|json|dot] [--semantics standard|robotics]
                        [--symbolic strategy.bdd.json] [--max-states N]
                        [--realizability-only] [--backend cudd|autoref] [--no-verify]
    fprimepy synth --slugsin FILE ...      (a slugs input file instead of a specification)
    fprimepy synth --json FILE ...         (a JSON game, the corpus's format)
    fprimepy synth explain SPEC            (interactive explanation of an unrealizable spec)

Exit codes: 0 realizable, 3 unrealizable, 2 bad input, 1 the strategy failed verification or has
more than ``--max-states`` states.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from fprimepy.errors import InputError, Location, RuntimeFault

if TYPE_CHECKING:
    from rich.console import Console

    from fprimepy.logic import GR1Game
    from fprimepy.synth import Solution
    from fprimepy.verify import VerificationReport

__all__ = ("register",)

_FORMATS = ("aut", "json", "dot")


_EXPLAIN = (
    "Explain why a specification has no strategy: print the diagnosis (the sentences that make "
    "it impossible), then play the robot against the environment's winning counterstrategy, as "
    "LTLMoP's Mopsy does: type the next values of the robot's propositions (region=porch "
    "attack=1); a move against the robot's rules is refused with the sentences it breaks."
)


def _explain_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="fprimepy synth explain", description=_EXPLAIN)
    p.add_argument("spec", nargs="?", metavar="SPEC", help="the unrealizable specification")
    p.add_argument("--slugsin", metavar="FILE", help="explain a slugs .slugsin game instead")
    p.add_argument("--json", metavar="FILE", help="explain a JSON game (corpus format) instead")
    p.add_argument(
        "--semantics",
        choices=("standard", "robotics"),
        help="initial states: standard (slugs's default) or robotics (LTLMoP's)",
    )
    p.add_argument("--backend", choices=("cudd", "autoref"), help="BDD library (default: fastest)")
    return p


class _Help(argparse.Action):
    """``--help``, and after ``synth explain`` the help of the explanation."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs: object) -> None:
        super().__init__(option_strings, dest, nargs=0, help="show this help message and exit")

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: object,
        option_string: str | None = None,
    ) -> None:
        words = getattr(namespace, "spec", None) or []
        (_explain_parser() if words[:1] == ["explain"] else parser).print_help()
        parser.exit()


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "synth",
        help="decide a specification's realizability and synthesize its strategy",
        description="Decide a specification's realizability and write its strategy automaton. "
        "Exit 0 realizable, 3 unrealizable, 2 bad input, 1 a strategy that fails verification "
        "or exceeds --max-states. 'fprimepy synth explain SPEC' explains an unrealizable one "
        "(see 'fprimepy synth explain --help').",
        add_help=False,
    )
    p.add_argument("-h", "--help", action=_Help)
    p.add_argument(
        "spec",
        nargs="*",
        metavar="SPEC",
        help="the specification file (or 'explain SPEC')",
    )
    source = p.add_mutually_exclusive_group()
    source.add_argument("--slugsin", metavar="FILE", help="read a slugs .slugsin game instead")
    source.add_argument("--json", metavar="FILE", help="read a JSON game (corpus format) instead")
    p.add_argument("-o", "--output", metavar="FILE", help="write the strategy automaton here")
    p.add_argument(
        "--format",
        choices=_FORMATS,
        help="automaton format (default: from the output file's suffix, else aut)",
    )
    p.add_argument(
        "--semantics",
        choices=("standard", "robotics"),
        default=None,
        help="initial states: standard (slugs's default) or robotics (LTLMoP's)",
    )
    p.add_argument(
        "--realizability-only", action="store_true", help="decide only; extract no strategy"
    )
    p.add_argument("--backend", choices=("cudd", "autoref"), help="BDD library (default: fastest)")
    p.add_argument("--no-reorder", action="store_true", help="switch off CUDD dynamic reordering")
    p.add_argument("--no-verify", action="store_true", help="skip the independent verifier")
    p.add_argument(
        "--symbolic",
        metavar="FILE",
        help="write the symbolic strategy (BDDs the executor runs without enumerating them; "
        "verified unless --no-verify) instead of an explicit one (both with -o)",
    )
    p.add_argument(
        "--max-states",
        type=int,
        default=200_000,
        metavar="N",
        help="give up the explicit strategy past N states (default 200000)",
    )
    p.set_defaults(func=run)


def _load_game(
    args: argparse.Namespace, spec: str | None
) -> tuple[GR1Game, dict[str, tuple[str, ...]]]:
    """The game, and the map's region -> pieces (empty without a map, or for a bare game)."""
    from fprimepy.synth import read_game_json, read_slugsin

    if args.slugsin:
        return read_slugsin(args.slugsin), {}
    if args.json:
        return read_game_json(args.json), {}
    if spec is None:
        raise InputError("synth: give a SPEC file, --slugsin FILE or --json FILE")
    path = Path(spec)
    if not path.is_file():
        raise InputError("no such specification file", Location(spec))
    if path.suffix.lower() == ".slugsin":
        return read_slugsin(path), {}
    if path.suffix.lower() == ".json":
        return read_game_json(path), {}
    from fprimepy.spec import compile_path

    compiled = compile_path(spec)
    regions = compiled.regions
    return compiled.game, dict(regions.mapping) if regions is not None else {}


def _format_of(args: argparse.Namespace) -> Literal["aut", "json", "dot"]:
    chosen = args.format
    if not chosen and args.output:
        chosen = Path(args.output).suffix.lstrip(".").lower()
    if chosen == "json":
        return "json"
    if chosen in ("dot", "gv"):
        return "dot"
    return "aut"


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.cli import EXIT_FAILURE, EXIT_OK, EXIT_UNREALIZABLE
    from fprimepy.cli._semantics import semantics_for
    from fprimepy.synth import solve

    console = Console(highlight=False, soft_wrap=True)
    positional: list[str] = list(args.spec)
    explain = bool(positional) and positional[0] == "explain"
    if explain:
        positional = positional[1:]
    if len(positional) > 1:
        raise InputError(f"synth: one SPEC file expected, got {len(positional)}")
    if positional and (args.slugsin or args.json):
        raise InputError("synth: give either SPEC or --slugsin/--json, not both")
    game, region_names = _load_game(args, positional[0] if positional else None)
    args.semantics = semantics_for(args.semantics, positional[0] if positional else None)
    if explain:
        from fprimepy.synth.diagnosis import explain as explain_game

        return explain_game(
            game, semantics=args.semantics, backend=args.backend, region_names=region_names
        )
    solution = solve(
        game,
        semantics=args.semantics,
        backend=args.backend,
        reorder=not args.no_reorder,
        progress=True,
    )
    console.print(solution)
    if not solution.realizable:
        from fprimepy.synth.diagnosis import diagnose

        console.print(diagnose(game, semantics=args.semantics, backend=args.backend))
        return EXIT_UNREALIZABLE
    if args.realizability_only:
        return EXIT_OK
    if args.symbolic:
        if _symbolic(console, game, solution, args) != EXIT_OK:
            return EXIT_FAILURE
        if not args.output:
            return EXIT_OK
    if args.max_states < 1:
        raise InputError(f"--max-states must be positive, not {args.max_states}")
    try:
        automaton = solution.strategy(max_states=args.max_states)
    except OverflowError as exc:
        raise RuntimeFault(
            f"{exc}: keep it symbolic with --symbolic FILE, or use --realizability-only"
        ) from exc
    console.print(
        f"strategy: {len(automaton)} states, {len(automaton.initial)} initial "
        f"({solution.stats.strategy_s:.3f} s)"
    )
    if not args.no_verify:
        from fprimepy.verify import verify

        if not _shown_ok(console, verify(game, automaton, semantics=args.semantics)):
            return EXIT_FAILURE
    if args.output:
        from fprimepy.formats import write_automaton

        write_automaton(automaton, args.output, format=_format_of(args))
        console.print(f"strategy written to {args.output}")
    return EXIT_OK


def _symbolic(console: Console, game: GR1Game, solution: Solution, args: argparse.Namespace) -> int:
    """Write (and verify) the symbolic strategy; exit 1 when it fails verification."""
    from fprimepy.cli import EXIT_FAILURE, EXIT_OK
    from fprimepy.files import write_atomic
    from fprimepy.formats import to_bdd_json

    controller = solution.controller()
    console.print(
        f"symbolic strategy: {len(controller)} states, {controller.transition_count} transitions "
        f"({solution.stats.strategy_s:.3f} s)"
    )
    if not args.no_verify:
        from fprimepy.verify import verify_symbolic

        if not _shown_ok(console, verify_symbolic(game, controller, semantics=args.semantics)):
            return EXIT_FAILURE
    write_atomic(Path(args.symbolic), to_bdd_json(controller))
    console.print(f"symbolic strategy written to {args.symbolic}")
    return EXIT_OK


def _shown_ok(console: Console, report: VerificationReport) -> bool:
    """Print the verifier's report; whether the strategy passed."""
    console.print(report)
    return report.ok
