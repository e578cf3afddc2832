"""Structured English text to :mod:`fprimepy.spec.ast` sentences.

The grammar is ``structured_english.lark`` (package data). Each non-empty line that is not a
comment is one sentence, parsed on its own so that an error names its line; columns are those of
the original line. Syntax errors become :class:`~fprimepy.errors.InputError` with
``file:line:col`` and a caret.

A sentence may nest its operators (``not``, ``and``, ``or``, ``implies``, ``iff``) and its
parentheses at most :data:`~fprimepy.logic.formula.MAX_NESTING` (100) levels deep: a deeper one is
refused at the column where it passes the limit, before anything recursive sees it.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import resources
from typing import Any

import lark
from lark import Token, Transformer, v_args

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import MAX_NESTING
from fprimepy.spec import ast

__all__ = (
    "SpecLine",
    "keywords",
    "parse_sentence",
    "parse_structured",
    "sentence_lines",
    "spec_lines",
)


@functools.cache
def _parser() -> lark.Lark:
    grammar = resources.files("fprimepy.spec").joinpath("structured_english.lark").read_text()
    return lark.Lark(grammar, parser="earley", lexer="basic", propagate_positions=True)


@functools.cache
def keywords() -> frozenset[str]:
    """The reserved words of the grammar (case-insensitive): they cannot name propositions."""
    words = set()
    for terminal in _parser().terminals:
        pattern = terminal.pattern
        if pattern.type == "str" and pattern.value.isalpha():
            words.add(pattern.value.lower())
    return frozenset(words)


@dataclass(frozen=True)
class SpecLine:
    """One line of specification text with its 1-based line number in the file."""

    line: int
    text: str


def sentence_lines(lines: Iterable[tuple[int, str]]) -> list[SpecLine]:
    """The numbered lines that hold a sentence (not blank, not only a comment)."""
    return [SpecLine(n, t) for n, t in lines if t.strip() and not t.strip().startswith("#")]


def spec_lines(text: str, first_line: int = 1) -> list[SpecLine]:
    """The lines of ``text`` that hold a sentence, numbered from ``first_line``."""
    return sentence_lines(enumerate(text.splitlines(), start=first_line))


def _phrase(token: Token) -> tuple[str, str, bool]:
    words = token.value.lower().split()
    negated = "not" in words
    past = any(w in ("was", "were", "sensed", "activated", "did") for w in words)
    tense = "past" if past else "present"
    last = words[-1]
    if last == "in":
        kind = "region"
    elif last.startswith("sens"):
        kind = "sensor"
    else:
        kind = "action"
    return tense, kind, negated


def _exprs(children: list[Any]) -> list[Any]:
    """The children that are AST nodes (connective tokens dropped)."""
    return [c for c in children if not isinstance(c, Token)]


class _ToAst(Transformer[Token, Any]):
    """Builds :mod:`ast` nodes; ``line`` is the file line the parsed text sits on."""

    def __init__(self, line: int) -> None:
        super().__init__()
        self.line = line

    def _pos(self, meta: Any) -> ast.Pos:
        return ast.Pos(self.line, getattr(meta, "column", 1))

    def _tpos(self, token: Token) -> ast.Pos:
        return ast.Pos(self.line, token.column or 1)

    # -------------------------------------------------------------- expressions
    @v_args(meta=True)
    def name(self, meta: Any, children: list[Token]) -> ast.Name:
        return ast.Name(str(children[0]), self._tpos(children[0]))

    @v_args(meta=True)
    def true(self, meta: Any, children: list[Token]) -> ast.BoolConst:
        return ast.BoolConst(True, self._pos(meta))

    @v_args(meta=True)
    def false(self, meta: Any, children: list[Token]) -> ast.BoolConst:
        return ast.BoolConst(False, self._pos(meta))

    @v_args(meta=True)
    def negation(self, meta: Any, children: list[Any]) -> ast.Not:
        return ast.Not(_exprs(children)[0], self._pos(meta))

    @v_args(meta=True)
    def and_expr(self, meta: Any, children: list[Any]) -> ast.And:
        return ast.And(tuple(_exprs(children)), self._pos(meta))

    @v_args(meta=True)
    def or_expr(self, meta: Any, children: list[Any]) -> ast.Or:
        return ast.Or(tuple(_exprs(children)), self._pos(meta))

    @v_args(meta=True)
    def implies_expr(self, meta: Any, children: list[Any]) -> ast.Implies:
        lhs, rhs = _exprs(children)
        return ast.Implies(lhs, rhs, self._pos(meta))

    @v_args(meta=True)
    def iff_expr(self, meta: Any, children: list[Any]) -> ast.Expr:
        args = _exprs(children)
        result: ast.Expr = args[0]
        for nxt in args[1:]:
            result = ast.Iff(result, nxt, self._pos(meta))
        return result

    @v_args(meta=True)
    def quantified(self, meta: Any, children: list[Token]) -> ast.Quantified:
        word, group = children
        quantifier: Any = word.value.lower()
        return ast.Quantified(quantifier, str(group), self._pos(meta), self._tpos(group))

    @v_args(meta=True)
    def corresponding(self, meta: Any, children: list[Token]) -> ast.Corresponding:
        return ast.Corresponding(str(children[-1]), self._pos(meta), self._tpos(children[-1]))

    @v_args(meta=True)
    def near(self, meta: Any, children: list[Token]) -> ast.Near:
        return ast.Near(str(children[-1]), None, self._pos(meta))

    @v_args(meta=True)
    def within(self, meta: Any, children: list[Token]) -> ast.Near:
        number, region = (c for c in children if c.type in ("NUMBER", "NAME"))
        return ast.Near(str(region), float(number), self._pos(meta))

    @v_args(meta=True)
    def between(self, meta: Any, children: list[Token]) -> ast.Between:
        first, second = (c for c in children if c.type == "NAME")
        return ast.Between(str(first), str(second), self._pos(meta))

    # -------------------------------------------------------------- conditions
    @v_args(meta=True)
    def bare(self, meta: Any, children: list[Any]) -> ast.Tensed:
        return ast.Tensed("bare", "any", False, children[0], self._pos(meta))

    @v_args(meta=True)
    def tensed(self, meta: Any, children: list[Any]) -> ast.Tensed:
        token, body = children
        tense, kind, negated = _phrase(token)
        return ast.Tensed(tense, kind, negated, body, self._tpos(token))  # type: ignore[arg-type]

    @v_args(meta=True)
    def edge(self, meta: Any, children: list[Any]) -> ast.Edge:
        token, prop = children
        kind: Any = "end" if token.value.lower().startswith("end") else "start"
        return ast.Edge(kind, prop, self._tpos(token))

    def connective(self, children: list[Token]) -> str:
        return "and" if children[0].value.lower() in ("and", "&") else "or"

    @v_args(meta=True)
    def condition(self, meta: Any, children: list[Any]) -> ast.Expr:
        # segments joined by and/or: "and" binds tighter than "or", as in LTLMoP's output.
        pos = self._pos(meta)
        disjuncts: list[list[ast.Expr]] = [[children[0]]]
        for i in range(1, len(children), 2):
            if children[i] == "or":
                disjuncts.append([children[i + 1]])
            else:
                disjuncts[-1].append(children[i + 1])
        ands: list[ast.Expr] = [d[0] if len(d) == 1 else ast.And(tuple(d), pos) for d in disjuncts]
        return ands[0] if len(ands) == 1 else ast.Or(tuple(ands), pos)

    # -------------------------------------------------------------- requirements
    @v_args(meta=True)
    def safety(self, meta: Any, children: list[Any]) -> ast.Safety:
        return ast.Safety(_exprs(children)[0], self._pos(meta))

    @v_args(meta=True)
    def liveness(self, meta: Any, children: list[Any]) -> ast.Liveness:
        return ast.Liveness(_exprs(children)[0], self._pos(meta))

    @v_args(meta=True)
    def go_and_stay(self, meta: Any, children: list[Any]) -> ast.GoAndStay:
        return ast.GoAndStay(_exprs(children)[0], self._pos(meta))

    @v_args(meta=True)
    def at_least_once(self, meta: Any, children: list[Any]) -> ast.AtLeastOnce:
        return ast.AtLeastOnce(_exprs(children)[0], self._pos(meta))

    @v_args(meta=True)
    def stay(self, meta: Any, children: list[Any]) -> ast.Stay:
        return ast.Stay(self._pos(meta))

    # -------------------------------------------------------------- sentences
    @v_args(meta=True)
    def env_init(self, meta: Any, children: list[Any]) -> ast.EnvInit:
        return ast.EnvInit(_exprs(children)[0], self._pos(meta))

    def sys_region(self, children: list[Any]) -> tuple[str, ast.Expr]:
        return ("region", children[0])

    def sys_props(self, children: list[Any]) -> tuple[str, ast.Expr]:
        return ("props", children[0])

    @v_args(meta=True)
    def sys_init(self, meta: Any, children: list[Any]) -> ast.SysInit:
        parts: dict[str, ast.Expr] = dict(c for c in children if isinstance(c, tuple))
        return ast.SysInit(parts.get("region"), parts.get("props"), self._pos(meta))

    @v_args(meta=True)
    def plain(self, meta: Any, children: list[Any]) -> ast.Plain:
        return ast.Plain(children[0], self._pos(meta))

    @v_args(meta=True)
    def if_then(self, meta: Any, children: list[Any]) -> ast.Conditional:
        cond, req = _exprs(children)
        return ast.Conditional("if", cond, req, self._pos(meta))

    @v_args(meta=True)
    def unless(self, meta: Any, children: list[Any]) -> ast.Conditional:
        req, cond = _exprs(children)
        return ast.Conditional("unless", cond, req, self._pos(meta))

    @v_args(meta=True)
    def iff(self, meta: Any, children: list[Any]) -> ast.Conditional:
        req, cond = _exprs(children)
        return ast.Conditional("iff", cond, req, self._pos(meta))

    @v_args(meta=True)
    def memory(self, meta: Any, children: list[Any]) -> ast.Memory:
        target, set_on, reset_on = _exprs(children)
        return ast.Memory(target, set_on, reset_on, self._pos(meta))

    @v_args(meta=True)
    def toggle(self, meta: Any, children: list[Any]) -> ast.Toggle:
        target, cond = _exprs(children)
        return ast.Toggle(target, cond, self._pos(meta))

    @v_args(meta=True)
    def after_each(self, meta: Any, children: list[Any]) -> ast.AfterEachTime:
        cond, req = _exprs(children)
        return ast.AfterEachTime(cond, req, self._pos(meta))

    @v_args(meta=True)
    def group_def(self, meta: Any, children: list[Any]) -> ast.GroupDef:
        name = children[0]
        members = tuple(c for c in children[1:] if not isinstance(c, Token))
        return ast.GroupDef(str(name), members, self._pos(meta))

    def name_list(self, children: list[ast.Name]) -> tuple[ast.Name, ...]:
        return tuple(children)

    @v_args(meta=True)
    def correspondence(self, meta: Any, children: list[Any]) -> ast.Correspondence:
        left, right = children
        return ast.Correspondence(left, right, self._pos(meta))

    def start(self, children: list[Any]) -> ast.Sentence:
        result: ast.Sentence = _exprs(children)[0]
        return result


def _expected(exc: lark.exceptions.UnexpectedInput) -> str:
    expected = getattr(exc, "expected", None) or getattr(exc, "allowed", None) or set()
    words = sorted({_terminal_word(t) for t in expected})
    if not words:
        return ""
    if len(words) > 6:
        words = [*words[:6], "..."]
    return "; expected " + ", ".join(words)


_SPECIAL = {
    "NAME": "a name",
    "NUMBER": "a number",
    "PHRASE": "a phrase such as 'you are in'",
    "EDGE": "'start of'",
    "_END": "'.'",
}


def _terminal_word(name: str) -> str:
    if name in _SPECIAL:
        return _SPECIAL[name]
    try:
        pattern = _parser().get_terminal(name).pattern
    except KeyError:
        return name.lower()
    if pattern.type == "str":
        return repr(pattern.value)
    return name.lower()


#: first words of SLURP's natural language (ltlmop.md §1.8) and what structured English says
_INSTEAD = {
    "patrol": "'visit X'",
    "avoid": "'always not X'",
    "search": "'visit X'",
    "goto": "'go to X'",
    "when": "'if ... then ...'",
    "whenever": "'if ... then ...'",
    "never": "'always not X'",
}


def _hint(text: str) -> str:
    words = text.split()
    first = words[0].lower() if words else ""
    if first in _INSTEAD:
        return f" ('{words[0]}' is not structured English: write {_INSTEAD[first]})"
    return ""


def parse_sentence(text: str, line: int = 1, file: str | None = None) -> ast.Sentence:
    """Parse one sentence written on ``line`` of ``file``.

    Raises:
        InputError: with the line, the column and a caret, when the text is not a sentence.
    """
    try:
        return _parse(text, line, file)
    except InputError as exc:
        hint = _hint(text)
        if not hint:
            raise
        raise InputError(exc.message + hint, exc.location, source_line=exc.source_line) from None


#: the parse tree nodes that nest a formula one level deeper
_OPERATORS = frozenset({"negation", "and_expr", "or_expr", "implies_expr", "iff_expr"})


def _too_deep(col: int, line: int, file: str | None, text: str, what: str) -> InputError:
    return InputError(
        f"{what} nested more than {MAX_NESTING} levels deep",
        Location(file, line, col),
        source_line=text,
    )


def _check_parentheses(text: str, line: int, file: str | None) -> None:
    """Refuse parentheses nested past the limit (before parsing: Earley is slow on them)."""
    depth = 0
    for index, char in enumerate(text):
        if char == "(":
            depth += 1
            if depth > MAX_NESTING:
                raise _too_deep(index + 1, line, file, text, "parentheses")
        elif char == ")":
            depth -= 1
        elif char == "#":
            return


def _check_nesting(tree: lark.Tree[Token], line: int, file: str | None, text: str) -> None:
    """Refuse operators nested past the limit; iterative, so any depth is measured."""
    todo: list[tuple[lark.Tree[Token], int]] = [(tree, 0)]
    while todo:
        node, depth = todo.pop()
        if node.data in _OPERATORS:
            depth += 1
            if depth > MAX_NESTING:
                column = getattr(node.meta, "column", 1)
                raise _too_deep(column, line, file, text, "operators (not, and, or, implies, iff)")
        todo.extend((child, depth) for child in node.children if isinstance(child, lark.Tree))


def _parse(text: str, line: int, file: str | None) -> ast.Sentence:
    _check_parentheses(text, line, file)
    try:
        tree = _parser().parse(text)
    except lark.exceptions.UnexpectedCharacters as exc:
        raise InputError(
            f"unexpected character {text[(exc.column or 1) - 1]!r}{_expected(exc)}",
            Location(file, line, exc.column),
            source_line=text,
        ) from None
    except lark.exceptions.UnexpectedEOF as exc:
        raise InputError(
            f"the sentence ends too early{_expected(exc)}",
            Location(file, line, len(text.rstrip()) + 1),
            source_line=text,
        ) from None
    except lark.exceptions.UnexpectedToken as exc:
        token = exc.token
        if token.type == "$END":
            raise InputError(
                f"the sentence ends too early{_expected(exc)}",
                Location(file, line, len(text.rstrip()) + 1),
                source_line=text,
            ) from None
        raise InputError(
            f"unexpected {token.value!r}: not a sentence of the structured English "
            f"grammar{_expected(exc)}",
            Location(file, line, token.column),
            source_line=text,
        ) from None
    _check_nesting(tree, line, file, text)
    result: ast.Sentence = _ToAst(line).transform(tree)
    return result


def parse_structured(text: str, file: str | None = None, first_line: int = 1) -> list[ast.Sentence]:
    """Every sentence of ``text`` (the ``Spec:`` body, or a native project's sentences)."""
    return [parse_sentence(sl.text, sl.line, file) for sl in spec_lines(text, first_line)]
