"""Read slugs's ``.slugsin`` input format into a :class:`~fprimepy.logic.GR1Game`.

Sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS] [SYS_TRANS] [ENV_LIVENESS]
[SYS_LIVENESS]``; one formula per line in prefix notation: ``& a b``, ``| a b``, ``! a``, ``^ a b``
(xor), ``1`` / ``0``, ``name'`` for the next value, and slugs's memoisation ``$ n f1 .. fn`` (the
value is ``fn``; ``?k`` inside refers to ``fk+1`` of the innermost ``$``). ``#`` starts a comment.
Lines of an init or safety section are conjoined; each liveness line is one ``[]<>`` conjunct.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from fprimepy.errors import InputError, Location
from fprimepy.logic import (
    FALSE,
    TRUE,
    And,
    Conjunct,
    Formula,
    GR1Game,
    Iff,
    Next,
    Not,
    Or,
    Origin,
    Var,
)
from fprimepy.synth.game_checks import check_game

__all__ = ("parse_slugsin", "read_slugsin")

_SECTIONS = {
    "[INPUT]": "env_vars",
    "[OUTPUT]": "sys_vars",
    "[ENV_INIT]": "env_init",
    "[SYS_INIT]": "sys_init",
    "[ENV_TRANS]": "env_safety",
    "[SYS_TRANS]": "sys_safety",
    "[ENV_LIVENESS]": "env_liveness",
    "[SYS_LIVENESS]": "sys_liveness",
}


class _Line:
    """The tokens of one formula line, with their columns, and a cursor."""

    def __init__(self, text: str, file: str, line: int) -> None:
        self.text = text
        self.file = file
        self.line = line
        self.tokens: list[tuple[str, int]] = []
        col = 0
        for piece in text.split():
            col = text.index(piece, col)
            self.tokens.append((piece, col + 1))
            col += len(piece)
        self.pos = 0

    def error(self, message: str, col: int | None = None) -> InputError:
        if col is None:
            col = self.tokens[self.pos][1] if self.pos < len(self.tokens) else len(self.text) + 1
        return InputError(message, Location(self.file, self.line, col), source_line=self.text)

    def next_token(self) -> tuple[str, int]:
        if self.pos >= len(self.tokens):
            raise self.error("formula ends too early (an operator is missing an operand)")
        token = self.tokens[self.pos]
        self.pos += 1
        return token


def _parse(line: _Line, variables: set[str], memory: list[Formula] | None) -> Formula:
    token, col = line.next_token()
    if token in ("&", "|", "^"):
        lhs = _parse(line, variables, memory)
        rhs = _parse(line, variables, memory)
        if token == "&":
            return And((lhs, rhs))
        if token == "|":
            return Or((lhs, rhs))
        return Not(Iff(lhs, rhs))
    if token == "!":
        return Not(_parse(line, variables, memory))
    if token == "1":
        return TRUE
    if token == "0":
        return FALSE
    if token == "$":
        count_token, count_col = line.next_token()
        if not count_token.isdigit() or int(count_token) == 0:
            raise line.error(f"'$' needs a positive count, not {count_token!r}", count_col)
        buffer: list[Formula] = []
        for _ in range(int(count_token)):
            buffer.append(_parse(line, variables, buffer))
        return buffer[-1]
    if token.startswith("?"):
        index_text = token[1:]
        if not index_text:
            index_text, col = line.next_token()
        if not index_text.isdigit():
            raise line.error(f"'?' needs a number, not {index_text!r}", col)
        index = int(index_text)
        if memory is None or index >= len(memory):
            raise line.error(f"'?{index}' refers to no earlier formula of a '$' block", col)
        return memory[index]
    primed = token.endswith("'")
    name = token[:-1] if primed else token
    if name not in variables:
        close = difflib.get_close_matches(name, sorted(variables), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise line.error(f"unknown variable {name!r}{hint}", col)
    var = Var(name)
    return Next(var) if primed else var


def parse_slugsin(text: str, file: str = "<slugsin>") -> GR1Game:
    """The game written in ``text`` (the contents of a ``.slugsin`` file).

    Raises:
        InputError: on an unknown section, an unknown variable, or a malformed formula.
    """
    parts: dict[str, list[Conjunct]] = {key: [] for key in _SECTIONS.values()}
    names: dict[str, list[str]] = {"env_vars": [], "sys_vars": []}
    formula_lines: list[tuple[str, _Line]] = []
    section: str | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.split("#", 1)[0].strip()
        if not stripped:
            continue
        if stripped.startswith("["):
            if stripped not in _SECTIONS:
                close = difflib.get_close_matches(stripped, list(_SECTIONS), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise InputError(
                    f"unknown section {stripped!r}{hint}",
                    Location(file, number, raw.index("[") + 1),
                    source_line=raw,
                )
            section = _SECTIONS[stripped]
            continue
        if section is None:
            raise InputError(
                "text before the first section", Location(file, number, 1), source_line=raw
            )
        if section in names:
            if len(stripped.split()) != 1:
                raise InputError(
                    "one variable name per line", Location(file, number, 1), source_line=raw
                )
            names[section].append(stripped)
        else:
            formula_lines.append((section, _Line(raw, file, number)))
    variables = set(names["env_vars"]) | set(names["sys_vars"])
    for section, line in formula_lines:
        formula = _parse(line, variables, None)
        if line.pos != len(line.tokens):
            raise line.error("extra text after the end of the formula")
        origin = Origin(kind="input", file=file, line=line.line, text=line.text.strip())
        parts[section].append(Conjunct(formula, origin))
    game = GR1Game(
        env_vars=tuple(names["env_vars"]),
        sys_vars=tuple(names["sys_vars"]),
        env_init=tuple(parts["env_init"]),
        sys_init=tuple(parts["sys_init"]),
        env_safety=tuple(parts["env_safety"]),
        sys_safety=tuple(parts["sys_safety"]),
        env_liveness=tuple(parts["env_liveness"]),
        sys_liveness=tuple(parts["sys_liveness"]),
        name=Path(file).stem,
    )
    check_game(game)
    return game


def read_slugsin(path: str | Path) -> GR1Game:
    """The game in the ``.slugsin`` file ``path``.

    Raises:
        InputError: if the file cannot be read or is malformed.
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read {path}: {exc.strerror}", Location(str(path))) from exc
    return parse_slugsin(text, str(path))
