"""slugs's input format (``.slugsin``), read and written: one conjunct per line, in prefix notation.

Sections ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS] [SYS_TRANS] [ENV_LIVENESS]
[SYS_LIVENESS]``; operators ``!``, ``&``, ``|``, ``^`` (xor, binary), ``name'`` for the next value,
``1`` / ``0`` for true / false, and slugs's memoisation ``$ n f1 .. fn`` (the value is ``fn``;
``?k`` inside refers to ``fk+1`` of the innermost ``$``); ``#`` starts a comment (slugs's
``README``, ``examples/*.slugsin``). Lines of an init or safety section are conjoined; each
liveness line is one ``[]<>`` conjunct.

The reader builds ``^ a b`` as ``!(a <-> b)`` and a chain of ``&`` (or of ``|``) as one ``And``
(``Or``): slugs writes ``a & b & c`` as ``& a & b c``, which is a conjunction of three, not three
levels of nesting (a subformula that a ``$`` block shares stays one formula). The writer writes an
``And`` of n as such a chain, so reading what was written gives the same formulas. Both are
iterative: a formula nested thousands deep is read (and then refused: at most
:data:`~fprimepy.logic.formula.MAX_NESTING` levels) and written without recursion.
"""

from __future__ import annotations

import difflib
import os
from dataclasses import dataclass, field
from pathlib import Path

from fprimepy.errors import InputError, Location
from fprimepy.files import write_atomic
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
    subformulas,
)
from fprimepy.logic.game import Conjunct, GR1Game, Origin, Part
from fprimepy.logic.game_checks import check_game
from fprimepy.reading import read_text

__all__ = (
    "SECTIONS",
    "game_to_slugsin",
    "parse_slugsin",
    "prefix",
    "read_slugsin",
    "write_slugsin",
)

#: the sections in file order: the variables (``None``), then the six parts
SECTIONS: tuple[tuple[str, Part | None], ...] = (
    ("INPUT", None),
    ("OUTPUT", None),
    ("ENV_INIT", "env_init"),
    ("SYS_INIT", "sys_init"),
    ("ENV_TRANS", "env_safety"),
    ("SYS_TRANS", "sys_safety"),
    ("ENV_LIVENESS", "env_liveness"),
    ("SYS_LIVENESS", "sys_liveness"),
)
_HEADERS = {f"[{name}]": part or name for name, part in SECTIONS}

# --------------------------------------------------------------------------- writing


def _tokens(f: Formula) -> list[str]:
    """The prefix tokens of ``f``, in one preorder walk (``next`` pushed to the variables)."""
    out: list[str] = []
    todo: list[str | tuple[Formula, bool]] = [(f, False)]
    while todo:
        item = todo.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        g, primed = item
        follow: list[str | tuple[Formula, bool]]
        match g:
            case Const(value):
                follow = ["1" if value else "0"]
            case Var(name):
                follow = [f"{name}'" if primed else name]
            case Next(arg):
                follow = [(arg, True)]
            case Not(Iff(lhs, rhs)):
                follow = ["^", (lhs, primed), (rhs, primed)]
            case Not(arg):
                follow = ["!", (arg, primed)]
            case And(args) | Or(args):
                op, unit = ("&", "1") if isinstance(g, And) else ("|", "0")
                follow = [unit] if not args else []
                for arg in args[:-1]:
                    follow += [op, (arg, primed)]
                follow += [(args[-1], primed)] if args else []
            case Implies(lhs, rhs):
                follow = ["|", "!", (lhs, primed), (rhs, primed)]
            case Iff(lhs, rhs):
                follow = ["!", "^", (lhs, primed), (rhs, primed)]
            case _:
                raise AssertionError(g)
        todo.extend(reversed(follow))
    return out


def prefix(f: Formula) -> str:
    """``f`` in slugs's prefix notation: ``(a & !b) -> c'`` is ``| ! & a ! b c'``."""
    return " ".join(_tokens(f))


def game_to_slugsin(game: GR1Game) -> str:
    """The text of the ``.slugsin`` file of ``game``, each conjunct's origin as a comment above."""
    out: list[str] = []
    if game.name:
        out.append(f"# {game.name} (written by fprimepy)")
    for section, part in SECTIONS:
        out.append(f"[{section}]")
        if part is None:
            out.extend(game.env_vars if section == "INPUT" else game.sys_vars)
        else:
            for conjunct in game.part(part):
                out.append(f"# {conjunct.origin}".replace("\n", " "))
                out.append(prefix(conjunct.formula))
        out.append("")
    return "\n".join(out)


def write_slugsin(game: GR1Game, path: str | os.PathLike[str]) -> Path:
    """Write ``game`` as a ``.slugsin`` file (atomically); returns the path."""
    return write_atomic(path, game_to_slugsin(game))


# --------------------------------------------------------------------------- reading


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


@dataclass
class _Open:
    """An operator still waiting for operands (``$``: its buffer is ``args``)."""

    op: str
    needs: int
    args: list[Formula] = field(default_factory=list)


def _build(op: str, args: list[Formula]) -> Formula:
    if op == "&":
        return And((args[0], args[1]))
    if op == "|":
        return Or((args[0], args[1]))
    if op == "^":
        return Not(Iff(args[0], args[1]))
    if op == "!":
        return Not(args[0])
    return args[-1]  # "$": the value of the block is its last formula


def _parse(line: _Line, variables: set[str]) -> Formula:
    """The prefix formula at the cursor of ``line``, with a stack instead of recursion."""
    stack: list[_Open] = []
    while True:
        token, col = line.next_token()
        if token in ("&", "|", "^"):
            stack.append(_Open(token, 2))
            continue
        if token == "!":
            stack.append(_Open(token, 1))
            continue
        if token == "$":
            count_token, count_col = line.next_token()
            if not count_token.isdigit() or int(count_token) == 0:
                raise line.error(f"'$' needs a positive count, not {count_token!r}", count_col)
            stack.append(_Open(token, int(count_token)))
            continue
        value = _leaf(line, token, col, variables, stack)
        while True:  # hand the value to the operators it completes
            if not stack:
                return value
            top = stack[-1]
            top.args.append(value)
            if len(top.args) < top.needs:
                break
            stack.pop()
            value = _build(top.op, top.args)


def _flatten(f: Formula) -> Formula:
    """``f`` with every chain of binary ``And`` (``Or``) made one ``And`` (``Or``); iterative.

    A subformula used more than once (a ``$`` block's) is rebuilt once and not merged into the
    chains that use it, so sharing, and the size of the formula, are kept.
    """
    uses: dict[int, int] = {}
    todo = [f]
    while todo:
        g = todo.pop()
        uses[id(g)] = uses.get(id(g), 0) + 1
        if uses[id(g)] == 1:
            todo.extend(subformulas(g))
    done: dict[int, Formula] = {}
    parts: dict[int, tuple[Formula, ...]] = {}
    stack: list[Formula] = [f]
    while stack:
        g = stack[-1]
        if id(g) in done:
            stack.pop()
            continue
        operands = parts.get(id(g))
        if operands is None:
            operands = subformulas(g)
            if isinstance(g, And | Or):
                chain: list[Formula] = []
                pending = list(reversed(operands))
                while pending:
                    a = pending.pop()
                    if type(a) is type(g) and uses[id(a)] == 1:
                        pending.extend(reversed(subformulas(a)))
                    else:
                        chain.append(a)
                operands = tuple(chain)
            parts[id(g)] = operands
            missing = [a for a in operands if id(a) not in done]
            if missing:
                stack.extend(missing)
                continue
        stack.pop()
        built = tuple(done[id(a)] for a in operands)
        match g:
            case And():
                done[id(g)] = And(built)
            case Or():
                done[id(g)] = Or(built)
            case Not():
                done[id(g)] = Not(built[0])
            case Next():
                done[id(g)] = Next(built[0])
            case Iff():
                done[id(g)] = Iff(built[0], built[1])
            case Implies():
                done[id(g)] = Implies(built[0], built[1])
            case _:
                done[id(g)] = g
    return done[id(f)]


def _leaf(line: _Line, token: str, col: int, variables: set[str], stack: list[_Open]) -> Formula:
    if token == "1":
        return TRUE
    if token == "0":
        return FALSE
    if token.startswith("?"):
        index_text = token[1:]
        if not index_text:
            index_text, col = line.next_token()
        if not index_text.isdigit():
            raise line.error(f"'?' needs a number, not {index_text!r}", col)
        index = int(index_text)
        memory = next((o.args for o in reversed(stack) if o.op == "$"), None)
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
    parts: dict[str, list[Conjunct]] = {part: [] for _, part in SECTIONS if part is not None}
    names: dict[str, list[str]] = {"INPUT": [], "OUTPUT": []}
    formula_lines: list[tuple[str, _Line]] = []
    section: str | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        stripped = raw.split("#", 1)[0].strip()
        if not stripped:
            continue
        if stripped.startswith("["):
            if stripped not in _HEADERS:
                close = difflib.get_close_matches(stripped, list(_HEADERS), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise InputError(
                    f"unknown section {stripped!r}{hint}",
                    Location(file, number, raw.index("[") + 1),
                    source_line=raw,
                )
            section = _HEADERS[stripped]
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
    variables = set(names["INPUT"]) | set(names["OUTPUT"])
    for section, line in formula_lines:
        formula = _flatten(_parse(line, variables))
        if line.pos != len(line.tokens):
            raise line.error("extra text after the end of the formula")
        depth = nesting(formula)
        if depth > MAX_NESTING:
            raise line.error(
                f"the formula is nested {depth} levels deep: at most {MAX_NESTING} levels of "
                "operators are allowed",
                line.tokens[0][1] if line.tokens else 1,
            )
        origin = Origin(kind="input", file=file, line=line.line, text=line.text.strip())
        parts[section].append(Conjunct(formula, origin))
    game = GR1Game(
        env_vars=tuple(names["INPUT"]),
        sys_vars=tuple(names["OUTPUT"]),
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


def read_slugsin(path: str | os.PathLike[str]) -> GR1Game:
    """The game in the ``.slugsin`` file ``path``.

    Raises:
        InputError: if the file cannot be read or is malformed.
    """
    return parse_slugsin(read_text(path, what="game"), str(path))
