"""Infix LTL text to GR(1) conjuncts (grammar ``ltl_formula.lark``).

A formula is a conjunction of GR(1) conjuncts: ``[]<>(φ)`` is liveness, ``[](φ)`` is safety
(``φ`` may use ``next`` once), anything else is an initial condition. ``resolve`` turns each
variable name into a formula (a region name into its pieces' codes, ``e.x`` into ``x``), or
raises; it is called with the name's column so that errors point at it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from typing import Any, Literal

import lark
from lark import Token, Transformer

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import FALSE, TRUE, Formula, Iff, Implies, Next, Not, Var, conj, disj

__all__ = ("TemporalKind", "parse_ltl", "plain_resolver")

TemporalKind = Literal["init", "safety", "liveness"]
Resolver = Callable[[str, int], Formula]


@functools.cache
def _parser() -> lark.Lark:
    grammar = resources.files("fprimepy.spec").joinpath("ltl_formula.lark").read_text()
    return lark.Lark(grammar, parser="lalr")


@dataclass(frozen=True)
class _Temporal:
    kind: TemporalKind
    body: Formula


@dataclass(frozen=True)
class _Eventually:
    body: Formula


@dataclass(frozen=True)
class _Conjuncts:
    items: tuple[_Temporal | Formula, ...]


def plain_resolver(name: str, column: int) -> Formula:
    """Every name is a variable (LTLMoP's ``e.``/``s.`` prefixes dropped)."""
    return Var(name[2:] if name[:2] in ("e.", "s.") else name)


class _ToFormula(Transformer[Token, Any]):
    def __init__(self, resolve: Resolver, error: Callable[[str, int], InputError]) -> None:
        super().__init__()
        self.resolve = resolve
        self.error = error

    def _plain(self, item: Any, column: int = 1) -> Formula:
        if isinstance(item, _Eventually):
            raise self.error(
                "'<>' alone is not GR(1): write '[]<>' for a liveness conjunct", column
            )
        if isinstance(item, _Temporal | _Conjuncts):
            raise self.error(
                "a temporal operator ([] or []<>) may only be applied to a whole conjunct (GR(1))",
                column,
            )
        result: Formula = item
        return result

    def var(self, children: list[Token]) -> Formula:
        token = children[0]
        return self.resolve(str(token), token.column or 1)

    def true(self, children: list[Token]) -> Formula:
        return TRUE

    def false(self, children: list[Token]) -> Formula:
        return FALSE

    def negation(self, children: list[Any]) -> Formula:
        return Not(self._plain(children[0]))

    def primed(self, children: list[Any]) -> Formula:
        return Next(self._plain(children[0]))

    def next_state(self, children: list[Any]) -> Formula:
        return Next(self._plain(children[0]))

    def and_(self, children: list[Any]) -> Any:
        if any(isinstance(c, _Temporal | _Conjuncts) for c in children):
            items: list[_Temporal | Formula] = []
            for c in children:
                items.extend(c.items if isinstance(c, _Conjuncts) else [c])
            return _Conjuncts(tuple(items))
        return conj(children)

    def or_(self, children: list[Any]) -> Formula:
        return disj(self._plain(c) for c in children)

    def implies(self, children: list[Any]) -> Formula:
        return Implies(self._plain(children[0]), self._plain(children[1]))

    def iff(self, children: list[Any]) -> Formula:
        result = self._plain(children[0])
        for c in children[1:]:
            result = Iff(result, self._plain(c))
        return result

    def always(self, children: list[Any]) -> _Temporal:
        child = children[0]
        if isinstance(child, _Eventually):
            return _Temporal("liveness", child.body)
        return _Temporal("safety", self._plain(child))

    def eventually(self, children: list[Any]) -> _Eventually:
        return _Eventually(self._plain(children[0]))

    def start(self, children: list[Any]) -> Any:
        return children[0]


def parse_ltl(
    text: str,
    *,
    file: str | None = None,
    line: int = 1,
    column: int = 1,
    resolve: Resolver = plain_resolver,
    source_line: str | None = None,
    default: TemporalKind = "init",
) -> list[tuple[TemporalKind, Formula]]:
    """The GR(1) conjuncts of one formula written at ``line``:``column`` of ``file``.

    ``default`` is the kind of a conjunct with no temporal operator (a GR(1) YAML safety list
    holds bare formulas).

    Raises:
        InputError: on a syntax error, an unknown name (from ``resolve``) or a non-GR(1) shape.
    """

    def error(message: str, col: int) -> InputError:
        return InputError(message, Location(file, line, column + col - 1), source_line=source_line)

    try:
        tree = _parser().parse(text)
    except lark.exceptions.UnexpectedInput as exc:
        col = getattr(exc, "column", None)
        token = getattr(exc, "token", None)
        if (token is not None and token.type == "$END") or not isinstance(col, int) or col < 1:
            raise error("the formula ends too early", len(text.rstrip()) + 1) from None
        raise error(
            f"cannot parse the formula here ({text[col - 1 : col + 9]!r}...)", col
        ) from None

    def located(name: str, col: int) -> Formula:
        try:
            return resolve(name, col)
        except InputError as exc:
            raise error(exc.message, col) from None

    try:
        result = _ToFormula(located, error).transform(tree)
    except lark.exceptions.VisitError as exc:
        if isinstance(exc.orig_exc, InputError):
            raise exc.orig_exc from None
        raise
    items = result.items if isinstance(result, _Conjuncts) else (result,)
    out: list[tuple[TemporalKind, Formula]] = []
    for item in items:
        if isinstance(item, _Eventually):
            raise error("'<>' alone is not GR(1): write '[]<>' for a liveness conjunct", 1)
        if isinstance(item, _Temporal):
            out.append((item.kind, item.body))
        else:
            out.append((default, item))
    return out
