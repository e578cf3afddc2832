"""Formulas as plain JSON data (nested lists), for configuration files: ``["&", ["v", "a"], ["X", ...]]``."""

from __future__ import annotations

from typing import Any

from fprimepy.logic.formula import And, Const, Formula, Iff, Implies, Next, Not, Or, Var

__all__ = ("formula_from_data", "formula_to_data")


def formula_to_data(f: Formula) -> Any:
    match f:
        case Const(value):
            return value
        case Var(name):
            return ["v", name]
        case Next(arg):
            return ["X", formula_to_data(arg)]
        case Not(arg):
            return ["!", formula_to_data(arg)]
        case And(args):
            return ["&", *(formula_to_data(a) for a in args)]
        case Or(args):
            return ["|", *(formula_to_data(a) for a in args)]
        case Implies(lhs, rhs):
            return ["->", formula_to_data(lhs), formula_to_data(rhs)]
        case Iff(lhs, rhs):
            return ["<->", formula_to_data(lhs), formula_to_data(rhs)]


def formula_from_data(data: Any) -> Formula:
    """The formula :func:`formula_to_data` wrote.

    Raises:
        ValueError: if ``data`` is not such a formula.
    """
    if isinstance(data, bool):
        return Const(data)
    if not isinstance(data, list) or not data:
        raise ValueError(f"not a formula: {data!r}")
    op, *args = data
    if op == "v" and len(args) == 1 and isinstance(args[0], str):
        return Var(args[0])
    parts = [formula_from_data(a) for a in args]
    if op == "X" and len(parts) == 1:
        return Next(parts[0])
    if op == "!" and len(parts) == 1:
        return Not(parts[0])
    if op == "&":
        return And(tuple(parts))
    if op == "|":
        return Or(tuple(parts))
    if op == "->" and len(parts) == 2:
        return Implies(parts[0], parts[1])
    if op == "<->" and len(parts) == 2:
        return Iff(parts[0], parts[1])
    raise ValueError(f"not a formula: {data!r}")
