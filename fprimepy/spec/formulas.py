"""Small operations on :mod:`fprimepy.logic` formulas that the front end and the exports need."""

from __future__ import annotations

from collections.abc import Callable

from fprimepy.logic.formula import (
    And,
    Const,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
    conj,
    disj,
)

__all__ = ("literal", "push_next", "substitute")


def literal(name: str, value: bool, primed: bool = False) -> Formula:
    """``name`` or ``!name``, under ``next`` when ``primed``."""
    atom: Formula = Var(name)
    if primed:
        atom = Next(atom)
    return atom if value else Not(atom)


def substitute(f: Formula, fn: Callable[[str, bool], Formula]) -> Formula:
    """Replace every variable by ``fn(name, primed)`` (``primed``: it sits under ``next``).

    The result carries no ``next`` operator of its own: ``fn`` decides where ``next`` goes.
    """

    def go(g: Formula, primed: bool) -> Formula:
        match g:
            case Const():
                return g
            case Var(name):
                return fn(name, primed)
            case Next(arg):
                return go(arg, True)
            case Not(arg):
                return Not(go(arg, primed))
            case And(args):
                return conj(go(a, primed) for a in args) if args else g
            case Or(args):
                return disj(go(a, primed) for a in args) if args else g
            case Implies(lhs, rhs):
                return Implies(go(lhs, primed), go(rhs, primed))
            case Iff(lhs, rhs):
                return Iff(go(lhs, primed), go(rhs, primed))

    return go(f, False)


def push_next(f: Formula) -> Formula:
    """The formula with ``next`` on variables only: ``next(a & b)`` -> ``next(a) & next(b)``."""
    return substitute(f, lambda name, primed: Next(Var(name)) if primed else Var(name))
