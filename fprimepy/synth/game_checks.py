"""Well-formedness of a :class:`~fprimepy.logic.GR1Game` before it is turned into BDDs.

A GR(1) game is well formed when its variable names are distinct, every formula names only declared
variables, initial conditions have no ``next``, and the environment's safety never mentions the
system's next values (the system moves after the environment: Bloem et al. 2012, Sec. 2).
"""

from __future__ import annotations

import difflib

from fprimepy.errors import InputError, Location
from fprimepy.logic import Conjunct, GR1Game
from fprimepy.logic.formula import variables

__all__ = ("check_game",)


def _error(conjunct: Conjunct, message: str) -> InputError:
    origin = conjunct.origin
    location = Location(origin.file, origin.line) if origin.file or origin.line else None
    return InputError(message, location, source_line=origin.text or None)


def check_game(game: GR1Game) -> None:
    """Raise :class:`InputError` naming the first ill-formed part of ``game``."""
    seen: set[str] = set()
    for name in (*game.env_vars, *game.sys_vars):
        if name in seen:
            raise InputError(f"variable {name!r} is declared twice")
        seen.add(name)
    env = set(game.env_vars)
    for part, conjunct in game.conjuncts():
        for name, primed in sorted(variables(conjunct.formula)):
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
