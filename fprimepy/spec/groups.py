"""Groups, quantifiers and correspondences: sentences in, sentences without ``each``/``all`` out.

* ``Group G is a, b, c`` defines ``G`` (and ``G`` without a trailing ``s``: ``rooms`` -> ``room``),
  for a later line; the member ``empty`` is ignored (LTLMoP, grammar.pdf §4.4).
* ``each G`` anywhere copies the whole sentence once per member (LTLMoP's NLTK parser, §1.7);
  so does ``any G`` when the sentence also says ``the corresponding H``.
* ``all G`` in a requirement copies the sentence once per member; in a condition it stays a
  conjunction (``any G``: a disjunction), which the lowering expands.
* ``the corresponding H`` is the member of ``H`` that goes with the current member: the one named
  by an ``a, b correspond to x, y`` line, else the member at the same position.
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.spec import ast

__all__ = ("Expansion", "GroupTable", "expand_sentences", "walk")


def walk(node: Any) -> Iterator[Any]:
    """Every AST node under ``node`` (itself included), depth first."""
    if isinstance(node, tuple):
        for item in node:
            yield from walk(item)
        return
    if not dataclasses.is_dataclass(node) or isinstance(node, ast.Pos):
        return
    yield node
    for f in dataclasses.fields(node):
        yield from walk(getattr(node, f.name))


def _replace(node: Any, fn: Callable[[Any], Any | None]) -> Any:
    """Rebuild ``node`` bottom-up, replacing each sub-node for which ``fn`` returns non-None."""
    if isinstance(node, tuple):
        return tuple(_replace(item, fn) for item in node)
    if not dataclasses.is_dataclass(node) or isinstance(node, ast.Pos):
        return node
    replaced = fn(node)
    if replaced is not None:
        return replaced
    changes = {f.name: _replace(getattr(node, f.name), fn) for f in dataclasses.fields(node)}
    return dataclasses.replace(node, **changes)  # type: ignore[type-var]


@dataclass
class GroupTable:
    """The groups and correspondences defined so far."""

    groups: dict[str, tuple[ast.Expr, ...]] = field(default_factory=dict)
    correspond: dict[str, set[str]] = field(default_factory=dict)
    aliases: set[str] = field(default_factory=set)

    def names(self) -> list[str]:
        """The group names as defined (the singular aliases left out)."""
        return [g for g in self.groups if g not in self.aliases]

    def define(self, sentence: ast.GroupDef) -> None:
        members = tuple(
            m for m in sentence.members if not (isinstance(m, ast.Name) and m.name == "empty")
        )
        self.groups[sentence.name] = members
        self.aliases.discard(sentence.name)
        singular = sentence.name[:-1]
        if sentence.name.endswith("s") and singular and singular not in self.groups:
            self.groups[singular] = members
            self.aliases.add(singular)

    def relate(self, sentence: ast.Correspondence) -> None:
        for a, b in zip(sentence.left, sentence.right, strict=False):
            self.correspond.setdefault(a.name, set()).add(b.name)
            self.correspond.setdefault(b.name, set()).add(a.name)

    def members(
        self, group: str, pos: ast.Pos, file: str | None, source: str
    ) -> tuple[ast.Expr, ...]:
        if group not in self.groups:
            close = difflib.get_close_matches(group, self.names(), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(
                f"no group named {group!r} is defined before this line "
                f"(write 'Group {group} is ...' first){hint}",
                Location(file, pos.line, pos.column),
                source_line=source,
            )
        return self.groups[group]

    def corresponding(
        self, item: ast.Expr, index: int, group: str, pos: ast.Pos, file: str | None, source: str
    ) -> ast.Expr:
        members = self.members(group, pos, file, source)
        if isinstance(item, ast.Name):
            for m in members:
                if isinstance(m, ast.Name) and m.name in self.correspond.get(item.name, set()):
                    return m
        if index < len(members):
            return members[index]
        raise InputError(
            f"group {group!r} has no member corresponding to member {index + 1} of the "
            f"quantified group",
            Location(file, pos.line, pos.column),
            source_line=source,
        )


@dataclass(frozen=True)
class Expansion:
    """A sentence after quantifier expansion, with the sentence it came from."""

    original: ast.Sentence
    sentence: ast.Sentence


def _swap(old: ast.Expr, new: ast.Expr) -> Callable[[Any], Any | None]:
    return lambda node: new if node == old else None


def _requirement_of(sentence: ast.Sentence) -> Any:
    if isinstance(sentence, ast.Plain | ast.Conditional):
        return sentence.requirement
    if isinstance(sentence, ast.AfterEachTime):
        return sentence.goal
    return None


#: the most sentences one sentence may stand for (its quantifiers multiply: ``all G`` three
#: times over a group of 20 regions is 8000 sentences)
MAX_EXPANSION = 10_000


def _expand_one(
    sentence: ast.Sentence, table: GroupTable, file: str | None, source: str
) -> list[ast.Sentence]:
    """The sentences without quantifiers that ``sentence`` stands for, in order; iterative."""
    result: list[ast.Sentence] = []
    todo = [sentence]
    while todo:
        current = todo.pop()
        copies = _expand_step(current, table, file, source)
        if copies is None:
            result.append(current)
        else:
            todo.extend(reversed(copies))
        if len(result) + len(todo) > MAX_EXPANSION:
            raise InputError(
                f"this sentence stands for more than {MAX_EXPANSION} sentences (each, all and "
                "any multiply them): split it",
                Location(file, sentence.pos.line, sentence.pos.column),
                source_line=source,
            )
    return result


def _expand_step(
    sentence: ast.Sentence, table: GroupTable, file: str | None, source: str
) -> list[ast.Sentence] | None:
    """One quantifier of ``sentence`` expanded (the copies), or ``None`` when none is left."""
    nodes = list(walk(sentence))
    quantifiers = [n for n in nodes if isinstance(n, ast.Quantified)]
    corresponding = [n for n in nodes if isinstance(n, ast.Corresponding)]
    for c in corresponding:
        table.members(c.group, c.group_pos or c.pos, file, source)
    # each G (or any G with "the corresponding"): copy the whole sentence.
    driver = next((q for q in quantifiers if q.quantifier == "each"), None)
    if driver is None and corresponding:
        driver = next((q for q in quantifiers if q.quantifier == "any"), None)
    if driver is not None:
        members = table.members(driver.group, driver.group_pos or driver.pos, file, source)
        copies = []
        for index, member in enumerate(members):

            def fn(node: Any, member: ast.Expr = member, index: int = index) -> Any | None:
                if node == driver:
                    return member
                if isinstance(node, ast.Corresponding):
                    return table.corresponding(
                        member, index, node.group, node.group_pos or node.pos, file, source
                    )
                return None

            copies.append(_replace(sentence, fn))
        return copies
    if corresponding:
        c = corresponding[0]
        raise InputError(
            "'the corresponding' needs an 'each' or 'any' group in the same sentence",
            Location(file, c.pos.line, c.pos.column),
            source_line=source,
        )
    requirement = _requirement_of(sentence)
    if requirement is not None:
        req_nodes = list(walk(requirement))
        for q in (n for n in req_nodes if isinstance(n, ast.Quantified)):
            members = table.members(q.group, q.group_pos or q.pos, file, source)
            if q.quantifier == "all":
                copies = [_replace(sentence, _swap(q, m)) for m in members]
                return copies
            if isinstance(requirement, ast.Safety):
                raise InputError(
                    f"'any {q.group}' cannot be used in a safety requirement "
                    f"(write 'all {q.group}', or one sentence per member)",
                    Location(file, q.pos.line, q.pos.column),
                    source_line=source,
                )
    for q in quantifiers:
        table.members(q.group, q.group_pos or q.pos, file, source)
    return None


def expand_sentences(
    sentences: list[ast.Sentence], sources: dict[int, str], file: str | None
) -> tuple[list[Expansion], GroupTable]:
    """Expand ``each``/``all``/``the corresponding`` in order; ``sources`` maps line -> text."""
    table = GroupTable()
    result: list[Expansion] = []
    for sentence in sentences:
        source = sources.get(sentence.pos.line, "")
        if isinstance(sentence, ast.GroupDef):
            table.define(sentence)
            continue
        if isinstance(sentence, ast.Correspondence):
            table.relate(sentence)
            continue
        for expanded in _expand_one(sentence, table, file, source):
            result.append(Expansion(sentence, expanded))
    return result, table
