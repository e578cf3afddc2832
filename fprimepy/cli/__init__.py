"""The ``fprimepy`` command line: one module per verb in this package.

Each verb module defines ``register(subparsers)``, which adds its parser and sets ``func`` to a
function taking the parsed arguments and returning the exit code. Modules are discovered, so adding
a verb never touches this file.

Exit codes: 0 success, 1 a failure while running, 2 bad input, 3 a specification with no strategy.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Callable, Sequence

from rich.console import Console

from fprimepy.cli._import_path import apply_import_paths
from fprimepy.errors import InputError, RuntimeFault
from fprimepy.version import VERSION

__all__ = ("EXIT_BAD_INPUT", "EXIT_FAILURE", "EXIT_OK", "EXIT_UNREALIZABLE", "main")

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2
EXIT_UNREALIZABLE = 3

Handler = Callable[[argparse.Namespace], int]


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error and exit code 2, as for every other bad input."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fprimepy",
        description="Robot missions in structured English, synthesized into verified F Prime-style "
        "component systems, generated and run.",
        epilog="Exit codes: 0 success, 1 failure while running, 2 bad input, 3 no strategy.",
    )
    parser.add_argument("--version", action="version", version=f"fprimepy {VERSION}")
    sub = parser.add_subparsers(dest="verb", required=True, metavar="VERB", parser_class=_Parser)
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Handler = args.func
    err = Console(stderr=True, highlight=False, soft_wrap=True)
    try:
        apply_import_paths(args)
        return func(args)
    except InputError as exc:
        err.print(f"error: {exc.context()}", markup=False)
        return EXIT_BAD_INPUT
    except RuntimeFault as exc:
        err.print(f"failure: {exc}", markup=False)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        return EXIT_FAILURE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
