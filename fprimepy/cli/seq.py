"""``fprimepy seq check|run FILE``: check a command sequence, or run it on a deployment.

``fprimepy seq run FILE TOPOLOGY`` runs the deployment here for the length of the sequence;
``fprimepy seq run FILE --connect HOST:PORT`` sends it to a ``fprimepy run --serve``, checked
against the dictionary the server sends (``--dictionary FILE`` overrides it). Every line is checked
first; a bad one is reported as ``file:line:col`` and nothing is sent. The exit status is 0 when
every command answered OK, otherwise the failing command's response code.
"""

from __future__ import annotations

import argparse

from fprimepy.cli._ground_options import add_token_option
from fprimepy.cli._import_path import add_import_path_option

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "seq",
        help="check or run a command sequence",
        description="Command sequences (F Prime's plain-text .seq: one command per line with an absolute or relative time): check one against a dictionary, or run it.",
    )
    verbs = p.add_subparsers(dest="seq_verb", required=True, metavar="VERB")
    check = verbs.add_parser(
        "check",
        help="check a sequence against a dictionary or topology",
        description="Check every line of a sequence: the command exists, its arguments have the right number and types, the times are valid. Exit 2 at the first bad line.",
    )
    check.add_argument("file", help="sequence file")
    check.add_argument("dictionary", metavar="DICTIONARY", help="JSON dictionary or topology YAML")
    add_import_path_option(check)
    check.set_defaults(func=_check)
    run = verbs.add_parser(
        "run",
        help="run a sequence",
        description="Run a sequence on TOPOLOGY here, or --connect to a 'fprimepy run --serve'. "
        "Over --connect the dictionary comes from the server; --dictionary FILE overrides it.",
    )
    run.add_argument("file", help="sequence file")
    run.add_argument("topology", nargs="?", default=None, help="run this topology here")
    add_import_path_option(run)
    run.add_argument(
        "--connect", default=None, metavar="HOST:PORT", help="send it to a 'fprimepy run --serve'"
    )
    run.add_argument(
        "--dictionary",
        default=None,
        metavar="FILE",
        help="with --connect: JSON dictionary or topology YAML (default: the server's)",
    )
    add_token_option(run)
    run.add_argument("--virtual-time", action="store_true", help="in-process: virtual clock")
    run.set_defaults(func=_run)


def _print_steps(sequence: object) -> None:
    from rich.console import Console

    console = Console(highlight=False, soft_wrap=True)
    for step in sequence.steps:  # type: ignore[attr-defined]
        console.print(f"{step.line:>4}  {step.when:<24} {step.command.name}", markup=False)


def _check(args: argparse.Namespace) -> int:
    from fprimepy.gds.dictionary import load_dictionary
    from fprimepy.gds.sequence import load_sequence

    sequence = load_sequence(args.file, load_dictionary(args.dictionary))
    _print_steps(sequence)
    print(f"{args.file}: {len(sequence)} command(s), OK")
    return 0


def _run(args: argparse.Namespace) -> int:
    import asyncio

    from rich.console import Console

    from fprimepy.core.fw import CmdResponse
    from fprimepy.gds.dictionary import load_dictionary
    from fprimepy.gds.records import time_text
    from fprimepy.gds.sequence import Step, load_sequence, run_sequence
    from fprimepy.gds.session import open_ground, remote_dictionary

    if not (args.connect or args.topology):
        from fprimepy.errors import InputError

        raise InputError("seq run needs a TOPOLOGY to run here, or --connect HOST:PORT")
    # checked before anything runs; over --connect without a file, once the server's has come
    dictionary = (
        remote_dictionary(args.dictionary) if args.connect else load_dictionary(args.topology)
    )
    sequence = load_sequence(args.file, dictionary) if dictionary is not None else None
    console = Console(highlight=False, soft_wrap=True)

    def show(step: Step, response: CmdResponse, at: float) -> None:
        console.print(
            f"{time_text(at)} {args.file}:{step.line} {step.command.name}: {response.name}",
            markup=False,
        )

    async def main() -> int:
        async with open_ground(
            topology=args.topology,
            connect=args.connect,
            dictionary=dictionary if args.connect else None,
            virtual_time=args.virtual_time,
            token_file=args.token_file,
        ) as ground:
            steps = sequence
            if steps is None:
                steps = load_sequence(args.file, ground.dictionary)
            result = await run_sequence(steps, ground, on_step=show)
        failed = result.failed
        return 0 if failed is None else int(failed[1])

    code = asyncio.run(main())
    console.print(
        f"sequence {args.file}: " + ("done" if code == 0 else f"stopped (response {code})")
    )
    return code
