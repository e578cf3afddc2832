"""Comparing games read back from a file with the games that were written."""

from __future__ import annotations

from fprimepy.logic.formula import conj
from fprimepy.logic.game import PARTS, GR1Game

__all__ = ("same_game",)


def same_game(back: GR1Game, game: GR1Game, *, init_as_one: bool = False) -> None:
    """``back`` has the variables, the name and the formulas, part by part, of ``game``.

    ``init_as_one``: the initial conditions of a side are compared as one conjunction (a format
    that writes them as one formula). Origins are not compared: a reader says where it read.
    """
    assert (back.env_vars, back.sys_vars) == (game.env_vars, game.sys_vars)
    assert back.name == game.name
    for part in PARTS:
        ours = [c.formula for c in back.part(part)]
        theirs = [c.formula for c in game.part(part)]
        if init_as_one and part.endswith("_init"):
            assert conj(ours) == conj(theirs), part
        else:
            assert ours == theirs, part
