"""A small formula evaluator of the verifier's own, so that it shares no code with the solver.

A formula is compiled once into a Python closure over two valuations, the current state and the
next state (for the variables under ``next``); evaluating the closure is several times faster than
walking the tree for every transition of a large automaton.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from fprimepy.logic.formula import And, Const, Formula, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.types import VarName

__all__ = ("Evaluator", "compile_formula", "mentioned")

State = Mapping[VarName, bool]
Evaluator = Callable[[State, State], bool]
"""``ev(current, next) -> bool``; ``next`` is ignored by formulas without ``next``."""


def compile_formula(f: Formula) -> Evaluator:
    """A closure computing ``f`` on a (current, next) pair of valuations."""
    return _compile(f, primed=False)


def _compile(f: Formula, primed: bool) -> Evaluator:
    match f:
        case Const(value):
            return lambda cur, nxt: value
        case Var(name):
            if primed:
                return lambda cur, nxt: nxt[name]
            return lambda cur, nxt: cur[name]
        case Next(arg):
            return _compile(arg, True)
        case Not(arg):
            inner = _compile(arg, primed)
            return lambda cur, nxt: not inner(cur, nxt)
        case And(args):
            parts = tuple(_compile(a, primed) for a in args)
            return lambda cur, nxt: all(p(cur, nxt) for p in parts)
        case Or(args):
            parts = tuple(_compile(a, primed) for a in args)
            return lambda cur, nxt: any(p(cur, nxt) for p in parts)
        case Implies(lhs, rhs):
            a, b = _compile(lhs, primed), _compile(rhs, primed)
            return lambda cur, nxt: (not a(cur, nxt)) or b(cur, nxt)
        case Iff(lhs, rhs):
            a, b = _compile(lhs, primed), _compile(rhs, primed)
            return lambda cur, nxt: a(cur, nxt) == b(cur, nxt)


def mentioned(f: Formula) -> tuple[set[VarName], set[VarName]]:
    """The variables ``f`` reads: ``(current-state names, next-state names)``."""
    current: set[VarName] = set()
    nxt: set[VarName] = set()

    def walk(g: Formula, primed: bool) -> None:
        match g:
            case Const():
                return
            case Var(name):
                (nxt if primed else current).add(name)
            case Next(arg):
                walk(arg, True)
            case Not(arg):
                walk(arg, primed)
            case And(args) | Or(args):
                for a in args:
                    walk(a, primed)
            case Implies(lhs, rhs) | Iff(lhs, rhs):
                walk(lhs, primed)
                walk(rhs, primed)

    walk(f, False)
    return current, nxt
