"""Formulas for people: region codes written back as piece and region names.

``(!bit0 & bit1 & !bit2 & bit3)`` is piece ``p6``; a disjunction of pieces that is exactly one
region's pieces is that region: ``(p5 | p6)`` -> ``left``; "every bit keeps its value" is
LTLMoP's ``STAY_THERE``. Used by ``fprimepy spec check --ltl``.
"""

from __future__ import annotations

from collections.abc import Callable

from fprimepy.logic.formula import And, Formula, Iff, Implies, Next, Not, Or, Var
from fprimepy.spec.regions import Regions

__all__ = ("readable",)


def _literal(f: Formula) -> tuple[str, bool, bool] | None:
    """``(variable, value, primed)`` of a literal, else ``None``."""
    negated = isinstance(f, Not)
    atom = f.arg if isinstance(f, Not) else f
    if isinstance(atom, Var):
        return atom.name, not negated, False
    if isinstance(atom, Next) and isinstance(atom.arg, Var):
        return atom.arg.name, not negated, True
    return None


def readable(f: Formula, regions: Regions | None) -> Formula:
    """``f`` with piece codes replaced by piece (or region) names, as variables."""
    if regions is None or regions.encoding.scheme != "binary" or not regions.encoding.bits:
        return f
    bits = set(regions.encoding.bits)
    codes = {frozenset(regions.encoding.valuation_of(p).items()): p for p in regions.pieces}
    by_pieces = {frozenset(v): r for r, v in regions.mapping.items() if v}

    def piece(g: Formula) -> tuple[str, bool] | None:
        if not isinstance(g, And):
            return None
        literals = [_literal(a) for a in g.args]
        if any(lit is None for lit in literals):
            return None
        names = {lit[0] for lit in literals if lit is not None}
        primes = {lit[2] for lit in literals if lit is not None}
        if names != bits or len(literals) != len(bits) or len(primes) != 1:
            return None
        code = frozenset((lit[0], lit[1]) for lit in literals if lit is not None)
        name = codes.get(code)
        return (name, primes.pop()) if name is not None else None

    def atom(name: str, primed: bool) -> Formula:
        return Next(Var(name)) if primed else Var(name)

    def piece_name(literals: list[Formula]) -> Formula | None:
        found = piece(And(tuple(literals)))
        if found is None:
            return None
        name, primed = found
        return atom(by_pieces.get(frozenset({name}), name), primed)

    stay = regions.stay()

    def go(g: Formula) -> Formula:
        if g == stay:
            return Var("STAY_THERE")
        found = piece(g)
        if found is not None:
            name, primed = found
            return atom(by_pieces.get(frozenset({name}), name), primed)
        match g:
            case Or(args):
                parts = [piece(a) for a in args]
                if all(p is not None for p in parts):
                    names = frozenset(p[0] for p in parts if p is not None)
                    primes = {p[1] for p in parts if p is not None}
                    if len(primes) == 1 and names in by_pieces:
                        return atom(by_pieces[names], primes.pop())
                return Or(tuple(go(a) for a in args))
            case And(args):
                return And(tuple(_merge_codes(list(args), bits, go, piece_name)))
            case Not(arg):
                return Not(go(arg))
            case Next(arg):
                return Next(go(arg))
            case Implies(lhs, rhs):
                return Implies(go(lhs), go(rhs))
            case Iff(lhs, rhs):
                return Iff(go(lhs), go(rhs))
        return g

    return go(f)


def _merge_codes(
    args: list[Formula],
    bits: set[str],
    go: Callable[[Formula], Formula],
    piece_name: Callable[[list[Formula]], Formula | None],
) -> list[Formula]:
    """The conjuncts of a flattened ``And``, a full piece code among them replaced by its name."""
    for primed in (False, True):
        indexes = [
            i
            for i, a in enumerate(args)
            if (lit := _literal(a)) is not None and lit[2] == primed and lit[0] in bits
        ]
        if indexes:
            named = piece_name([args[i] for i in indexes])
            if named is not None:
                rest = [a for i, a in enumerate(args) if i not in indexes]
                return [named, *(_merge_codes(rest, bits, go, piece_name) if rest else [])]
    return [go(a) for a in args]
