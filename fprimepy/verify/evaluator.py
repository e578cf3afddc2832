"""A small formula evaluator of the verifier's own, so that it shares no code with the solver.

A formula is compiled once into a Python function over two valuations, the current state and the
next state (for the variables under ``next``): the tree is translated to one Python expression
(names become dictionary lookups, quoted with ``repr``), which evaluates several times faster
than walking the tree for every transition of a large automaton.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from fprimepy.logic.formula import And, Const, Formula, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.types import VarName

__all__ = ("Evaluator", "compile_conjunction", "compile_formula", "mentioned")

State = Mapping[VarName, bool]
Evaluator = Callable[[State, State], bool]
"""``ev(current, next) -> bool``; ``next`` is ignored by formulas without ``next``."""


def compile_formula(f: Formula) -> Evaluator:
    """A function computing ``f`` on a (current, next) pair of valuations.

    The formula is translated to one Python expression over the two mappings (``c`` and ``n``),
    compiled once: evaluating it costs one call instead of a walk over the tree.
    """
    code = compile(f"lambda c, n: {_source(f, primed=False)}", "<formula>", "eval")
    evaluator: Evaluator = eval(code, {"__builtins__": {}})
    return evaluator


def compile_conjunction(fs: Sequence[Formula]) -> Evaluator:
    """A function computing the conjunction of ``fs`` (``True`` when empty)."""
    body = " and ".join(f"({_source(f, primed=False)})" for f in fs) or "True"
    evaluator: Evaluator = eval(
        compile(f"lambda c, n: {body}", "<formula>", "eval"), {"__builtins__": {}}
    )
    return evaluator


def _source(f: Formula, primed: bool) -> str:
    match f:
        case Const(value):
            return "True" if value else "False"
        case Var(name):
            return f"{'n' if primed else 'c'}[{name!r}]"
        case Next(arg):
            return _source(arg, True)
        case Not(arg):
            return f"(not {_source(arg, primed)})"
        case And(args):
            return "(" + " and ".join(_source(a, primed) for a in args) + ")" if args else "True"
        case Or(args):
            return "(" + " or ".join(_source(a, primed) for a in args) + ")" if args else "False"
        case Implies(lhs, rhs):
            return f"((not {_source(lhs, primed)}) or {_source(rhs, primed)})"
        case Iff(lhs, rhs):
            return f"({_source(lhs, primed)} == {_source(rhs, primed)})"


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
