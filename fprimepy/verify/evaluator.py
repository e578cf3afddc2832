"""A small formula evaluator of the verifier's own, so that it shares no code with the solver.

A formula is compiled once into a Python function over two valuations, the current state and the
next state (for the variables under ``next``): the tree is translated to one Python expression
(names become dictionary lookups, quoted with ``repr``), which evaluates several times faster
than walking the tree for every transition of a large automaton. The translation is iterative, and
a formula nested deeper than CPython compiles in one expression is cut into helper functions, so
a formula of any depth compiles (a depth of 199 used to end in a MemoryError).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from fprimepy.logic.formula import And, Const, Formula, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.types import VarName

__all__ = ("Evaluator", "compile_conjunction", "compile_formula", "mentioned")

State = Mapping[VarName, bool]
Evaluator = Callable[[State, State], bool]
"""``ev(current, next) -> bool``; ``next`` is ignored by formulas without ``next``."""


#: the deepest nesting of parentheses put into one compiled expression: CPython's parser refuses
#: about 200 (a MemoryError or "too many nested parentheses"), so deeper formulas are cut into
#: helper functions that call each other
_CHUNK = 50
#: a subformula reached twice (a memoised ``$`` of slugs) whose text is longer than this becomes a
#: helper, so that a shared subformula is translated once
_SHARED = 200


class _Translation:
    """Formulas to Python expressions over ``c`` (current state) and ``n`` (next state), with the
    helper functions they call (one namespace, filled as helpers are made).

    The walk is iterative (an explicit stack), so the depth of a formula costs no recursion.
    """

    def __init__(self) -> None:
        self.namespace: dict[str, object] = {"__builtins__": {}}
        self._done: dict[tuple[int, bool], tuple[str, int]] = {}  # -> (source, nesting)
        self._helpers: dict[tuple[int, bool], str] = {}
        self._keep: list[Formula] = []  # the formulas whose ids are keys above stay alive

    def _helper(self, key: tuple[int, bool], source: str) -> tuple[str, int]:
        name = self._helpers.get(key)
        if name is None:
            name = f"_h{len(self._helpers)}"
            code = compile(f"lambda c, n: {source}", "<formula>", "eval")
            self.namespace[name] = eval(code, self.namespace)
            self._helpers[key] = name
        return f"{name}(c, n)", 1

    def source(self, f: Formula, primed: bool = False) -> str:
        """``f`` as one Python expression (nested at most :data:`_CHUNK` deep)."""
        self._keep.append(f)
        done = self._done
        stack: list[tuple[Formula, bool, bool]] = [(f, primed, False)]
        while stack:
            g, p, expanded = stack.pop()
            key = (id(g), p)
            if key in done and not expanded:
                text, depth = done[key]
                if len(text) > _SHARED and key not in self._helpers:
                    done[key] = self._helper(key, text)
                continue
            children = _children(g, p)
            if not expanded and children:
                stack.append((g, p, True))
                stack.extend((child, cp, False) for child, cp in reversed(children))
                continue
            parts = [done[(id(child), cp)] for child, cp in children]
            text = _render(g, p, [t for t, _ in parts])
            depth = 1 + max((d for _, d in parts), default=0)
            done[key] = self._helper(key, text) if depth >= _CHUNK else (text, depth)
        return done[(id(f), primed)][0]


def _children(f: Formula, primed: bool) -> list[tuple[Formula, bool]]:
    match f:
        case Next(arg):
            return [(arg, True)]
        case Not(arg):
            return [(arg, primed)]
        case And(args) | Or(args):
            return [(a, primed) for a in args]
        case Implies(lhs, rhs) | Iff(lhs, rhs):
            return [(lhs, primed), (rhs, primed)]
    return []


def _render(f: Formula, primed: bool, parts: list[str]) -> str:
    match f:
        case Const(value):
            return "True" if value else "False"
        case Var(name):
            return f"{'n' if primed else 'c'}[{name!r}]"
        case Next():
            return parts[0]
        case Not():
            return f"(not {parts[0]})"
        case And(args):
            return "(" + " and ".join(parts) + ")" if args else "True"
        case Or(args):
            return "(" + " or ".join(parts) + ")" if args else "False"
        case Implies():
            return f"((not {parts[0]}) or {parts[1]})"
        case Iff():
            return f"({parts[0]} == {parts[1]})"
    raise TypeError(f"not a formula: {f!r}")


def compile_formula(f: Formula) -> Evaluator:
    """A function computing ``f`` on a (current, next) pair of valuations.

    The formula is translated to one Python expression over the two mappings (``c`` and ``n``),
    compiled once: evaluating it costs one call instead of a walk over the tree. A formula nested
    deeper than :data:`_CHUNK` is cut into helper functions, so any depth compiles.
    """
    translation = _Translation()
    code = compile(f"lambda c, n: {translation.source(f)}", "<formula>", "eval")
    evaluator: Evaluator = eval(code, translation.namespace)
    return evaluator


def compile_conjunction(fs: Sequence[Formula]) -> Evaluator:
    """A function computing the conjunction of ``fs`` (``True`` when empty)."""
    translation = _Translation()
    body = " and ".join(f"({translation.source(f)})" for f in fs) or "True"
    evaluator: Evaluator = eval(
        compile(f"lambda c, n: {body}", "<formula>", "eval"), translation.namespace
    )
    return evaluator


def mentioned(f: Formula) -> tuple[set[VarName], set[VarName]]:
    """The variables ``f`` reads: ``(current-state names, next-state names)``."""
    current: set[VarName] = set()
    nxt: set[VarName] = set()
    seen: set[tuple[int, bool]] = set()
    todo: list[tuple[Formula, bool]] = [(f, False)]
    while todo:
        g, primed = todo.pop()
        if (id(g), primed) in seen:
            continue
        seen.add((id(g), primed))
        if isinstance(g, Var):
            (nxt if primed else current).add(g.name)
        todo.extend(_children(g, primed))
    return current, nxt
