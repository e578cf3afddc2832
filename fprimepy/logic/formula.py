"""Propositional formulas with a one-step ``next`` operator: the body of every GR(1) conjunct.

The temporal operators ``[]`` and ``[]<>`` are not part of the tree: a :class:`~fprimepy.logic.game.GR1Game`
keeps its safety and liveness conjuncts in separate parts, so a conjunct's formula only needs the
current-state variables and their ``next`` values.

Formulas are frozen dataclasses, hashable and comparable; :func:`str` prints them in LTLMoP's infix
syntax (``!``, ``&``, ``|``, ``->``, ``<->``, ``next(...)``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TypeAlias

__all__ = (
    "FALSE",
    "MAX_NESTING",
    "TRUE",
    "And",
    "Const",
    "Formula",
    "Iff",
    "Implies",
    "Next",
    "Not",
    "Or",
    "Var",
    "conj",
    "disj",
    "evaluate",
    "nesting",
    "render_infix",
    "subformulas",
    "variables",
)

#: the deepest nesting of operators a formula a user writes may have: every front end refuses a
#: deeper one (``file:line:col: ... nested more than 100 levels deep``), so that nothing after it,
#: lowering, solving, checking, ever meets a formula deeper than it can handle (the compiler and
#: the solver are tested at three times this depth)
MAX_NESTING = 100


@dataclass(frozen=True)
class Const:
    value: bool

    def __str__(self) -> str:
        return "TRUE" if self.value else "FALSE"


@dataclass(frozen=True)
class Var:
    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Next:
    arg: Formula

    def __str__(self) -> str:
        return f"next({self.arg})"


@dataclass(frozen=True)
class Not:
    arg: Formula

    def __str__(self) -> str:
        return f"!{_wrap(self.arg)}"


@dataclass(frozen=True)
class And:
    args: tuple[Formula, ...]

    def __str__(self) -> str:
        return " & ".join(_wrap(a) for a in self.args) if self.args else "TRUE"


@dataclass(frozen=True)
class Or:
    args: tuple[Formula, ...]

    def __str__(self) -> str:
        return " | ".join(_wrap(a) for a in self.args) if self.args else "FALSE"


@dataclass(frozen=True)
class Implies:
    lhs: Formula
    rhs: Formula

    def __str__(self) -> str:
        return f"{_wrap(self.lhs)} -> {_wrap(self.rhs)}"


@dataclass(frozen=True)
class Iff:
    lhs: Formula
    rhs: Formula

    def __str__(self) -> str:
        return f"{_wrap(self.lhs)} <-> {_wrap(self.rhs)}"


Formula: TypeAlias = Const | Var | Next | Not | And | Or | Implies | Iff

TRUE = Const(True)
FALSE = Const(False)


def _wrap(f: Formula) -> str:
    if isinstance(f, Const | Var | Next | Not):
        return str(f)
    return f"({f})"


def conj(parts: Iterable[Formula]) -> Formula:
    """The conjunction of ``parts``, flattened, without ``TRUE``; ``TRUE`` when empty.

    Constants are recognised by type, not by ``==`` (a dataclass comparison per part made this a
    third of compiling a 900-region map)."""
    flat: list[Formula] = []
    for p in parts:
        if isinstance(p, And):
            flat.extend(p.args)
        elif not (isinstance(p, Const) and p.value):
            flat.append(p)
    if any(isinstance(f, Const) and not f.value for f in flat):
        return FALSE
    if not flat:
        return TRUE
    return flat[0] if len(flat) == 1 else And(tuple(flat))


def disj(parts: Iterable[Formula]) -> Formula:
    """The disjunction of ``parts``, flattened, without ``FALSE``; ``FALSE`` when empty."""
    flat: list[Formula] = []
    for p in parts:
        if isinstance(p, Or):
            flat.extend(p.args)
        elif not (isinstance(p, Const) and not p.value):
            flat.append(p)
    if any(isinstance(f, Const) and f.value for f in flat):
        return TRUE
    if not flat:
        return FALSE
    return flat[0] if len(flat) == 1 else Or(tuple(flat))


def variables(f: Formula) -> set[tuple[str, bool]]:
    """The variables of ``f`` as ``(name, primed)`` pairs; ``primed`` means under ``next``.

    Iterative (an explicit stack): no recursion, and no chain of nested generators, which costs
    each variable the depth it sits at."""
    found: set[tuple[str, bool]] = set()
    stack: list[tuple[Formula, bool]] = [(f, False)]
    while stack:
        g, primed = stack.pop()
        if isinstance(g, Var):
            found.add((g.name, primed))
        elif isinstance(g, Not):
            stack.append((g.arg, primed))
        elif isinstance(g, And | Or):
            stack.extend((a, primed) for a in g.args)
        elif isinstance(g, Next):
            stack.append((g.arg, True))
        elif isinstance(g, Implies | Iff):
            stack.append((g.lhs, primed))
            stack.append((g.rhs, primed))
    return found


def evaluate(f: Formula, current: dict[str, bool], nxt: dict[str, bool] | None = None) -> bool:
    """The truth value of ``f`` in ``current`` (and ``nxt`` for the variables under ``next``).

    Raises:
        KeyError: if a variable of ``f`` has no value.
    """
    match f:
        case Const(value):
            return value
        case Var(name):
            return current[name]
        case Next(arg):
            if nxt is None:
                raise KeyError(f"next({arg}) needs a next state")
            return evaluate(arg, nxt, None)
        case Not(arg):
            return not evaluate(arg, current, nxt)
        case And(args):
            return all(evaluate(a, current, nxt) for a in args)
        case Or(args):
            return any(evaluate(a, current, nxt) for a in args)
        case Implies(lhs, rhs):
            return (not evaluate(lhs, current, nxt)) or evaluate(rhs, current, nxt)
        case Iff(lhs, rhs):
            return evaluate(lhs, current, nxt) == evaluate(rhs, current, nxt)


Leaf = Callable[[Formula, Callable[[Formula], str]], str | None]


def render_infix(f: Formula, leaf: Leaf, is_atom: Callable[[Formula], bool]) -> str:
    """``f`` in an infix syntax (``!``, ``&``, ``|``, ``->``, ``<->``) whose leaves a tool chooses.

    ``leaf(g, render)`` renders a constant, a variable or a ``next`` however the target tool spells
    them (``render`` renders a subformula), or returns ``None`` to have ``g`` rendered here;
    ``is_atom(g)`` says whether ``g`` needs no parentheses as an operand.
    """

    def go(g: Formula) -> str:
        text = leaf(g, go)
        if text is not None:
            return text
        match g:
            case Not(arg):
                return f"!{wrap(arg)}"
            case And(args):
                return " & ".join(wrap(a) for a in args) if args else "TRUE"
            case Or(args):
                return " | ".join(wrap(a) for a in args) if args else "FALSE"
            case Implies(lhs, rhs):
                return f"{wrap(lhs)} -> {wrap(rhs)}"
            case Iff(lhs, rhs):
                return f"{wrap(lhs)} <-> {wrap(rhs)}"
        raise ValueError(f"no way to render {g!r}")

    def wrap(g: Formula) -> str:
        return go(g) if is_atom(g) else f"({go(g)})"

    return go(f)


def subformulas(f: Formula) -> tuple[Formula, ...]:
    """The direct operands of ``f`` (none for a variable or a constant)."""
    match f:
        case Next(arg) | Not(arg):
            return (arg,)
        case And(args) | Or(args):
            return args
        case Implies(lhs, rhs) | Iff(lhs, rhs):
            return (lhs, rhs)
    return ()


def nesting(f: Formula) -> int:
    """How deep ``f`` nests its operators (a variable or a constant: 0; ``!a``: 1).

    Iterative, and a subformula shared by several operands is measured once, so any formula
    (nested thousands deep, or a memoised slugs DAG) is measured in time linear in its size.
    """
    depth: dict[int, int] = {}
    todo: list[tuple[Formula, bool]] = [(f, False)]
    while todo:
        g, measured = todo.pop()
        if id(g) in depth:
            continue
        operands = subformulas(g)
        if measured or not operands:
            depth[id(g)] = 1 + max(depth[id(a)] for a in operands) if operands else 0
            continue
        todo.append((g, True))
        todo.extend((a, False) for a in operands if id(a) not in depth)
    return depth[id(f)]
