"""The one infix LTL grammar (``ltl_formula.lark``): text to formulas, and formulas to text.

Syntax: ``!`` (or ``~``), ``&``, ``^`` (xor), ``|``, ``->``, ``<->``, parentheses, ``TRUE`` /
``FALSE``, ``next(φ)`` or ``φ'`` for the next value, ``[]`` (always) and ``[]<>`` (always
eventually). Binding, tightest first: ``!``, ``'``, ``&``, ``^``, ``|``, ``->`` (right
associative), ``<->`` (left associative). The parser builds what is written: ``a & b & c`` is one
``And`` of three, ``(a & b) & c`` an ``And`` inside an ``And``, ``a ^ b`` is ``!(a <-> b)``.

:func:`parse_ltl` reads a conjunction of GR(1) conjuncts: ``[]<>(φ)`` is liveness, ``[](φ)`` safety,
anything else an initial condition (LTLMoP's raw LTL, JTLV's ``.ltl``, GR(1) YAML). ``resolve``
turns each variable name into a formula (a region name into its pieces' codes, ``e.x`` into ``x``)
or raises; errors point at the name. :func:`parse_infix` reads one formula without temporal
operators (a JSON game's conjunct). :func:`to_infix` writes a formula that :func:`parse_infix`
reads back as the same formula (``next`` is written on variables: ``next(a & b)`` as ``a' & b'``).

Parsing (LALR) and building (a non-recursive transformer) are iterative, so deeply nested input
does not reach Python's recursion limit; a formula nested deeper than
:data:`~fprimepy.logic.formula.MAX_NESTING` (100) levels is then refused, so that nothing after the
parser meets it. Errors name ``file:line:col``.
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib import resources
from typing import Any, Literal

import lark
from lark import Token, v_args
from lark.tree import Meta
from lark.visitors import Transformer_NonRecursive

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import (
    FALSE,
    MAX_NESTING,
    TRUE,
    And,
    Const,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
    nesting,
    render_infix,
)

__all__ = (
    "Resolver",
    "TemporalKind",
    "names_resolver",
    "parse_infix",
    "parse_ltl",
    "plain_resolver",
    "to_infix",
)

TemporalKind = Literal["init", "safety", "liveness"]
#: (name, its column) -> the formula the name stands for; raises :class:`InputError` (no location)
Resolver = Callable[[str, int], Formula]
#: (message, line, column inside the text) -> the error at that place of the file
_Locate = Callable[[str, int, int], InputError]

_EVENTUALLY_ALONE = "'<>' alone is not GR(1): write '[]<>' for a liveness conjunct"
_NOT_WHOLE = "a temporal operator ([] or []<>) may only be applied to a whole conjunct (GR(1))"
_NO_TEMPORAL = (
    "no temporal operator ([] or <>) here: the part a formula is in says whether it is an "
    "initial condition, a safety or a liveness conjunct"
)


@functools.cache
def _parser() -> lark.Lark:
    grammar = resources.files("fprimepy.formats").joinpath("ltl_formula.lark")
    return lark.Lark(grammar.read_text(encoding="utf-8"), parser="lalr", propagate_positions=True)


@dataclass(frozen=True)
class _Temporal:
    kind: TemporalKind
    body: Formula
    line: int
    column: int


@dataclass(frozen=True)
class _Eventually:
    body: Formula
    line: int
    column: int


@dataclass(frozen=True)
class _Conjuncts:
    items: tuple[_Temporal | _Eventually | Formula, ...]


_Item = _Temporal | _Eventually | Formula


def _position(items: Iterable[_Item]) -> tuple[int, int]:
    """Where the first temporal operator of ``items`` is (``(1, 1)`` when there is none)."""
    for item in items:
        if isinstance(item, _Temporal | _Eventually):
            return item.line, item.column
    return 1, 1


def plain_resolver(name: str, column: int) -> Formula:
    """Every name is a variable (LTLMoP's ``e.``/``s.`` prefixes dropped)."""
    return Var(name[2:] if name[:2] in ("e.", "s.") else name)


def names_resolver(names: Iterable[str]) -> Resolver:
    """Every name is a variable that must be one of ``names`` (else: the closest one suggested)."""
    known = frozenset(names)
    ordered = sorted(known)

    def resolve(name: str, column: int) -> Formula:
        if name in known:
            return Var(name)
        close = difflib.get_close_matches(name, ordered, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"unknown variable {name!r}{hint}")

    return resolve


class _ToFormula(Transformer_NonRecursive[Token, Any]):
    """The parse tree to formulas and temporal items; iterative, whatever the nesting depth."""

    def __init__(self, resolve: Resolver, locate: _Locate) -> None:
        super().__init__()
        self.resolve = resolve
        self.locate = locate

    def _plain(self, item: Any) -> Formula:
        if isinstance(item, _Eventually):
            raise self.locate(_EVENTUALLY_ALONE, item.line, item.column)
        if isinstance(item, _Temporal):
            raise self.locate(_NOT_WHOLE, item.line, item.column)
        if isinstance(item, _Conjuncts):
            raise self.locate(_NOT_WHOLE, *_position(item.items))
        result: Formula = item
        return result

    def var(self, children: list[Token]) -> Formula:
        token = children[0]
        try:
            return self.resolve(str(token), token.column or 1)
        except InputError as exc:
            raise self.locate(exc.message, token.line or 1, token.column or 1) from None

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
            items: list[_Item] = []
            for c in children:
                items.extend(c.items if isinstance(c, _Conjuncts) else [c])
            return _Conjuncts(tuple(items))
        return And(tuple(self._plain(c) for c in children))

    def xor(self, children: list[Any]) -> Formula:
        result = self._plain(children[0])
        for c in children[1:]:
            result = Not(Iff(result, self._plain(c)))
        return result

    def or_(self, children: list[Any]) -> Formula:
        return Or(tuple(self._plain(c) for c in children))

    def implies(self, children: list[Any]) -> Formula:
        return Implies(self._plain(children[0]), self._plain(children[1]))

    def iff(self, children: list[Any]) -> Formula:
        result = self._plain(children[0])
        for c in children[1:]:
            result = Iff(result, self._plain(c))
        return result

    @v_args(meta=True)
    def always(self, meta: Meta, children: list[Any]) -> _Temporal:
        child = children[0]
        if isinstance(child, _Eventually):
            return _Temporal("liveness", child.body, meta.line, meta.column)
        return _Temporal("safety", self._plain(child), meta.line, meta.column)

    @v_args(meta=True)
    def eventually(self, meta: Meta, children: list[Any]) -> _Eventually:
        return _Eventually(self._plain(children[0]), meta.line, meta.column)

    def start(self, children: list[Any]) -> Any:
        return children[0]


def _locator(
    text: str, file: str | None, line: int | None, column: int, source_line: str | None
) -> _Locate:
    """Errors at a place of ``text``, which starts at ``line``:``column`` of ``file``.

    The column offset applies to the text's first line; a later line of a multi-line text is a
    whole line of the file (and its own source line).
    """
    lines = text.split("\n")
    # without the file's line, the text's first line where it stands in it (so the caret fits)
    first = source_line if source_line is not None else " " * (column - 1) + lines[0]

    def locate(message: str, at_line: int, at_col: int) -> InputError:
        if at_line <= 1:
            return InputError(message, Location(file, line, column + at_col - 1), source_line=first)
        where = Location(file, None if line is None else line + at_line - 1, at_col)
        own = lines[at_line - 1] if at_line <= len(lines) else None
        return InputError(message, where, source_line=own)

    return locate


def _items(text: str, resolve: Resolver, locate: _Locate) -> tuple[_Item, ...]:
    try:
        tree = _parser().parse(text)
    except lark.exceptions.UnexpectedInput as exc:
        at_line, at_col = getattr(exc, "line", None), getattr(exc, "column", None)
        token = getattr(exc, "token", None)
        if (
            (token is not None and token.type == "$END")
            or not isinstance(at_line, int)
            or not isinstance(at_col, int)
            or at_line < 1
            or at_col < 1
        ):
            rest = text.rstrip().split("\n")
            raise locate("the formula ends too early", len(rest), len(rest[-1]) + 1) from None
        here = text.split("\n")[at_line - 1].rstrip("\r")[at_col - 1 : at_col + 9]
        raise locate(f"cannot parse the formula here ({here!r}...)", at_line, at_col) from None
    try:
        result = _ToFormula(resolve, locate).transform(tree)
    except lark.exceptions.VisitError as exc:
        if isinstance(exc.orig_exc, InputError):
            raise exc.orig_exc from None
        raise
    items: tuple[_Item, ...] = result.items if isinstance(result, _Conjuncts) else (result,)
    for item in items:
        if isinstance(item, _Temporal | _Eventually):
            depth, at = nesting(item.body), (item.line, item.column)
        else:
            depth, at = nesting(item), (1, 1)
        if depth > MAX_NESTING:
            raise locate(
                f"the formula is nested {depth} levels deep: at most {MAX_NESTING} levels of "
                "operators are allowed",
                *at,
            )
    return items


def parse_ltl(
    text: str,
    *,
    file: str | None = None,
    line: int | None = 1,
    column: int = 1,
    resolve: Resolver = plain_resolver,
    source_line: str | None = None,
    default: TemporalKind = "init",
) -> list[tuple[TemporalKind, Formula]]:
    """The GR(1) conjuncts of one formula written at ``line``:``column`` of ``file``.

    ``text`` may span lines (a JTLV ``LTLSPEC``); ``source_line`` is the file's line it starts
    on. ``default`` is the kind of a conjunct with no temporal operator (a GR(1) YAML safety list
    holds bare formulas).

    Raises:
        InputError: on a syntax error, an unknown name (from ``resolve``) or a non-GR(1) shape.
    """
    locate = _locator(text, file, line, column, source_line)
    out: list[tuple[TemporalKind, Formula]] = []
    for item in _items(text, resolve, locate):
        if isinstance(item, _Eventually):
            raise locate(_EVENTUALLY_ALONE, item.line, item.column)
        if isinstance(item, _Temporal):
            out.append((item.kind, item.body))
        else:
            out.append((default, item))
    return out


def parse_infix(
    text: str,
    names: Iterable[str] | None = None,
    *,
    file: str | None = None,
    line: int | None = 1,
    column: int = 1,
    source_line: str | None = None,
) -> Formula:
    """The formula ``text``, without temporal operators, written at ``line``:``column`` of ``file``.

    With ``names``, every variable must be one of them; without, every name is a variable.

    Raises:
        InputError: on a syntax error, an unknown variable or a temporal operator.
    """
    resolve = names_resolver(names) if names is not None else (lambda name, column: Var(name))
    locate = _locator(text, file, line, column, source_line)
    items = _items(text, resolve, locate)
    if len(items) != 1 or isinstance(items[0], _Temporal | _Eventually):
        raise locate(_NO_TEMPORAL, *_position(items))
    result: Formula = items[0]
    return result


def _is_atom(g: Formula) -> bool:
    return isinstance(g, Const | Var | Not) or (isinstance(g, Next) and isinstance(g.arg, Var))


def _leaf(primed: bool) -> Callable[[Formula, Callable[[Formula], str]], str | None]:
    def leaf(g: Formula, render: Callable[[Formula], str]) -> str | None:
        match g:
            case Const(value):
                return "TRUE" if value else "FALSE"
            case Var(name):
                return f"{name}'" if primed else name
            case Next(arg):
                return render_infix(arg, _leaf(True), _is_atom)
        return None

    return leaf


def to_infix(f: Formula) -> str:
    """``f`` in the infix syntax, the next value of ``x`` as ``x'`` (``next(a & b)`` is ``a' & b'``)."""
    return render_infix(f, _leaf(False), _is_atom)
