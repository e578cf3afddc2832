"""``fprimepy completion bash|zsh``: the shell completion script, made from the real parser.

eval "$(fprimepy completion bash)"                    # in ~/.bashrc
fprimepy completion zsh > ~/.zfunc/_fprimepy          # with fpath+=(~/.zfunc) in ~/.zshrc
"""

from __future__ import annotations

import argparse

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "completion",
        help="print the shell completion script for bash or zsh",
        description="Print a completion script for every verb, sub-verb and option of fprimepy "
        "(made by shtab from the command line's own parser). bash: "
        'eval "$(fprimepy completion bash)" in ~/.bashrc; zsh: write it as _fprimepy in a '
        "folder of $fpath.",
    )
    p.add_argument("shell", choices=("bash", "zsh"), help="the shell to complete in")
    p.set_defaults(func=_completion)


def _completion(args: argparse.Namespace) -> int:
    import shtab

    from fprimepy.cli import EXIT_OK, build_parser

    print(shtab.complete(build_parser(), shell=args.shell))
    return EXIT_OK
