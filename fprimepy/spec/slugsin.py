"""The slugs input format (``.slugsin``): one conjunct per line, in prefix notation.

Sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS] [SYS_TRANS] [ENV_LIVENESS]
[SYS_LIVENESS]``; operators ``!``, ``&``, ``|``, ``^`` (binary), ``'`` after a variable for its
next value, ``1`` / ``0`` for true / false (slugs's ``README``, ``examples/*.slugsin``).
"""

from __future__ import annotations

import os
from pathlib import Path

from fprimepy.logic.formula import And, Const, Formula, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.game import GR1Game, Part
from fprimepy.spec.formulas import push_next

__all__ = ("SECTIONS", "game_to_slugsin", "prefix", "write_slugsin")

SECTIONS: tuple[tuple[str, Part | None], ...] = (
    ("INPUT", None),
    ("OUTPUT", None),
    ("ENV_INIT", "env_init"),
    ("SYS_INIT", "sys_init"),
    ("ENV_TRANS", "env_safety"),
    ("SYS_TRANS", "sys_safety"),
    ("ENV_LIVENESS", "env_liveness"),
    ("SYS_LIVENESS", "sys_liveness"),
)


def _binary(op: str, args: tuple[Formula, ...], unit: str) -> list[str]:
    if not args:
        return [unit]
    tokens: list[str] = []
    for arg in args[:-1]:
        tokens.append(op)
        tokens.extend(_tokens(arg))
    tokens.extend(_tokens(args[-1]))
    return tokens


def _tokens(f: Formula) -> list[str]:
    match f:
        case Const(value):
            return ["1" if value else "0"]
        case Var(name):
            return [name]
        case Next(Var(name)):
            return [f"{name}'"]
        case Next(arg):
            return _tokens(push_next(Next(arg)))
        case Not(arg):
            return ["!", *_tokens(arg)]
        case And(args):
            return _binary("&", args, "1")
        case Or(args):
            return _binary("|", args, "0")
        case Implies(lhs, rhs):
            return ["|", "!", *_tokens(lhs), *_tokens(rhs)]
        case Iff(lhs, rhs):
            return ["!", "^", *_tokens(lhs), *_tokens(rhs)]
    raise AssertionError(f)


def prefix(f: Formula) -> str:
    """``f`` in slugs's prefix notation: ``(a & !b) -> c'`` is ``| ! & a ! b c'``."""
    return " ".join(_tokens(f))


def game_to_slugsin(game: GR1Game) -> str:
    """The text of the ``.slugsin`` file of ``game``, each conjunct's origin as a comment above."""
    out: list[str] = []
    if game.name:
        out.append(f"# {game.name} (written by fprimepy)")
    for section, part in SECTIONS:
        out.append(f"[{section}]")
        if part is None:
            out.extend(game.env_vars if section == "INPUT" else game.sys_vars)
        else:
            for conjunct in game.part(part):
                out.append(f"# {conjunct.origin}".replace("\n", " "))
                out.append(prefix(conjunct.formula))
        out.append("")
    return "\n".join(out)


def write_slugsin(game: GR1Game, path: str | os.PathLike[str]) -> None:
    """Write ``game`` as a ``.slugsin`` file."""
    Path(path).write_text(game_to_slugsin(game), encoding="utf-8")
