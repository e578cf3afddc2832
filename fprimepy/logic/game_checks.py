"""Well-formedness of a :class:`~fprimepy.logic.GR1Game`: what every reader and the solver check.

A GR(1) game is well formed when its variable names are distinct, every formula names only declared
variables, initial conditions have no ``next``, and the environment's safety never mentions the
system's next values (the system moves after the environment: Bloem et al. 2012, Sec. 2).

The walk over a formula is iterative and visits a shared subformula once, so a formula nested
thousands deep, or a memoised (``$``) one, is checked without recursion or blow-up.
"""

from __future__ import annotations

import difflib

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import And, Formula, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.game import Conjunct, GR1Game

__all__ = ("check_game",)


def _error(conjunct: Conjunct, message: str) -> InputError:
    origin = conjunct.origin
    location = Location(origin.file, origin.line) if origin.file or origin.line else None
    return InputError(message, location, source_line=origin.text or None)


def _variables(f: Formula) -> set[tuple[str, bool]]:
    """The ``(name, primed)`` pairs of ``f``, as :func:`~fprimepy.logic.formula.variables`."""
    found: set[tuple[str, bool]] = set()
    seen: set[tuple[int, bool]] = set()
    todo: list[tuple[Formula, bool]] = [(f, False)]
    while todo:
        g, primed = todo.pop()
        if (id(g), primed) in seen:
            continue
        seen.add((id(g), primed))
        match g:
            case Var(name):
                found.add((name, primed))
            case Next(arg):
                todo.append((arg, True))
            case Not(arg):
                todo.append((arg, primed))
            case And(args) | Or(args):
                todo.extend((a, primed) for a in reversed(args))
            case Implies(lhs, rhs) | Iff(lhs, rhs):
                todo.extend(((rhs, primed), (lhs, primed)))
    return found


def check_game(game: GR1Game) -> None:
    """Raise :class:`InputError` naming the first ill-formed part of ``game``."""
    seen: set[str] = set()
    for name in (*game.env_vars, *game.sys_vars):
        if name in seen:
            raise InputError(f"variable {name!r} is declared twice")
        seen.add(name)
    env = set(game.env_vars)
    for part, conjunct in game.conjuncts():
        for name, primed in sorted(_variables(conjunct.formula)):
            if name not in seen:
                close = difflib.get_close_matches(name, sorted(seen), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise _error(conjunct, f"unknown variable {name!r} in {part}{hint}")
            if primed and part in ("env_init", "sys_init"):
                raise _error(conjunct, f"{part} cannot use the next value {name}'")
            if primed and part == "env_safety" and name not in env:
                raise _error(
                    conjunct,
                    f"env_safety cannot use the system's next value {name}' "
                    "(the system moves after the environment)",
                )
