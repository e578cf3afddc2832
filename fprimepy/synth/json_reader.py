"""Read the corpus's JSON game format into a :class:`~fprimepy.logic.GR1Game`.

The file holds ``env_vars``, ``sys_vars`` and the six parts (``env_init``, ``sys_init``: a formula
or a list; ``env_safety``, ``sys_safety``, ``env_liveness``, ``sys_liveness``: lists), each formula
in infix syntax: ``!``, ``&``, ``|``, ``->``, ``<->``, ``^`` (xor), parentheses, ``TRUE`` /
``FALSE``, ``name'`` or ``next(...)`` for the next value. Binding, tightest first: ``!``, ``&``,
``^``, ``|``, ``->`` (right associative), ``<->``.
"""

from __future__ import annotations

import difflib
import json
import re
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.logic import (
    FALSE,
    TRUE,
    And,
    Conjunct,
    Formula,
    GR1Game,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Origin,
    Var,
)
from fprimepy.synth.game_checks import check_game

__all__ = ("parse_game_json", "parse_infix", "read_game_json")

_TOKEN = re.compile(r"\s*(<->|->|[!&|^()~]|[A-Za-z_][A-Za-z0-9_.\[\]]*'?)")
_PARTS = ("env_init", "sys_init", "env_safety", "sys_safety", "env_liveness", "sys_liveness")


class _Infix:
    """A recursive-descent parser over one formula string."""

    def __init__(self, text: str, names: set[str], where: Location, source: str) -> None:
        self.text = text
        self.names = names
        self.where = where
        self.source = source
        self.tokens: list[tuple[str, int]] = []
        pos = 0
        while pos < len(text):
            match = _TOKEN.match(text, pos)
            if match is None:
                if text[pos:].strip() == "":
                    break
                self.pos = 0
                raise self._error(f"unexpected character {text[pos]!r}", pos + 1)
            self.tokens.append((match.group(1), match.start(1) + 1))
            pos = match.end()
        self.pos = 0

    def _error(self, message: str, col: int | None = None) -> InputError:
        if col is None:
            col = self.tokens[self.pos][1] if self.pos < len(self.tokens) else len(self.text) + 1
        return InputError(
            f"{message} in {self.text!r} (column {col})", self.where, source_line=self.source
        )

    def _peek(self) -> str | None:
        return self.tokens[self.pos][0] if self.pos < len(self.tokens) else None

    def _take(self, expected: str | None = None) -> str:
        token = self._peek()
        if token is None or (expected is not None and token != expected):
            want = f"{expected!r}" if expected else "an operand"
            raise self._error(f"expected {want}")
        self.pos += 1
        return token

    def parse(self) -> Formula:
        formula = self._iff()
        if self._peek() is not None:
            raise self._error(f"unexpected {self._peek()!r}")
        return formula

    def _iff(self) -> Formula:
        lhs = self._implies()
        while self._peek() == "<->":
            self._take()
            lhs = Iff(lhs, self._implies())
        return lhs

    def _implies(self) -> Formula:
        lhs = self._or()
        if self._peek() == "->":
            self._take()
            return Implies(lhs, self._implies())
        return lhs

    def _or(self) -> Formula:
        args = [self._xor()]
        while self._peek() == "|":
            self._take()
            args.append(self._xor())
        return args[0] if len(args) == 1 else Or(tuple(args))

    def _xor(self) -> Formula:
        lhs = self._and()
        while self._peek() == "^":
            self._take()
            lhs = Not(Iff(lhs, self._and()))
        return lhs

    def _and(self) -> Formula:
        args = [self._unary()]
        while self._peek() == "&":
            self._take()
            args.append(self._unary())
        return args[0] if len(args) == 1 else And(tuple(args))

    def _unary(self) -> Formula:
        token = self._peek()
        if token in ("!", "~"):
            self._take()
            return Not(self._unary())
        if token == "(":
            self._take()
            inner = self._iff()
            self._take(")")
            return inner
        if token is None or token in ("&", "|", "^", "->", "<->", ")"):
            raise self._error("expected an operand")
        col = self.tokens[self.pos][1]
        self._take()
        if token in ("TRUE", "true"):
            return TRUE
        if token in ("FALSE", "false"):
            return FALSE
        if token == "next" and self._peek() == "(":
            self._take("(")
            inner = self._iff()
            self._take(")")
            return Next(inner)
        primed = token.endswith("'")
        name = token[:-1] if primed else token
        if name not in self.names:
            close = difflib.get_close_matches(name, sorted(self.names), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise self._error(f"unknown variable {name!r}{hint}", col)
        return Next(Var(name)) if primed else Var(name)


def parse_infix(
    text: str, names: set[str], where: Location | None = None, source: str | None = None
) -> Formula:
    """The formula written in infix syntax in ``text``, over the variables ``names``.

    Raises:
        InputError: on a syntax error or an unknown variable.
    """
    return _Infix(text, names, where or Location(), source or text).parse()


def _line_finder(raw: str) -> dict[str, list[int]]:
    """For each JSON string literal in ``raw``, the lines it appears on (in file order)."""
    lines: dict[str, list[int]] = {}
    for number, line in enumerate(raw.splitlines(), start=1):
        for match in re.finditer(r'"((?:[^"\\]|\\.)*)"', line):
            try:
                value = json.loads(match.group(0))
            except ValueError:
                continue
            lines.setdefault(value, []).append(number)
    return lines


def _strings(data: dict[str, Any], key: str, file: str) -> list[str]:
    value = data.get(key, [])
    if isinstance(value, str):
        return [value]
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return list(value)
    raise InputError(f"{key!r} must be a formula string or a list of them", Location(file))


def parse_game_json(raw: str, file: str = "<json>") -> GR1Game:
    """The game written in the JSON text ``raw``.

    Raises:
        InputError: if the text is not a JSON game or a formula is malformed.
    """
    try:
        data = json.loads(raw)
    except json.JSONDecodeError as exc:
        raise InputError(f"not JSON: {exc.msg}", Location(file, exc.lineno, exc.colno)) from exc
    if not isinstance(data, dict):
        raise InputError("a JSON game is an object", Location(file))
    env_vars = _strings(data, "env_vars", file)
    sys_vars = _strings(data, "sys_vars", file)
    names = set(env_vars) | set(sys_vars)
    lines = _line_finder(raw)
    parts: dict[str, tuple[Conjunct, ...]] = {}
    for key in _PARTS:
        conjuncts = []
        for text in _strings(data, key, file):
            candidates = lines.get(text, [])
            line = candidates.pop(0) if candidates else None
            where = Location(file, line)
            formula = parse_infix(text, names, where, text)
            conjuncts.append(
                Conjunct(formula, Origin(kind="input", file=file, line=line, text=text))
            )
        parts[key] = tuple(conjuncts)
    name = data.get("name")
    game = GR1Game(
        env_vars=tuple(env_vars),
        sys_vars=tuple(sys_vars),
        env_init=parts["env_init"],
        sys_init=parts["sys_init"],
        env_safety=parts["env_safety"],
        sys_safety=parts["sys_safety"],
        env_liveness=parts["env_liveness"],
        sys_liveness=parts["sys_liveness"],
        name=name if isinstance(name, str) else Path(file).stem,
    )
    check_game(game)
    return game


def read_game_json(path: str | Path) -> GR1Game:
    """The game in the JSON file ``path``.

    Raises:
        InputError: if the file cannot be read or is malformed.
    """
    try:
        raw = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read {path}: {exc.strerror}", Location(str(path))) from exc
    return parse_game_json(raw, str(path))
