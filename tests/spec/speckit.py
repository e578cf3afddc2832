"""Helpers for the specification tests: the reference test setup, a normaliser, a slugsin reader.

The setup is the one of ``reference/ltlmop.md`` §1.4: regions r1..r5 in a line (3 bits, bit0 the
MSB, r1 = 000 ... r5 = 100), sensors person and fire, actions pick_up and radio, custom carrying.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Iterable, Sequence

from fprimepy.formats.infix import parse_ltl
from fprimepy.logic.formula import And, Const, Formula, Next, Not, Or, Var, evaluate, variables
from fprimepy.logic.game import GR1Game, Part
from fprimepy.spec import (
    Action,
    CompiledSpec,
    Options,
    Project,
    Regions,
    SourceText,
    lower_project,
    make_encoding,
)
from fprimepy.spec.formulas import push_next

LINE = ("r1", "r2", "r3", "r4", "r5")


def line_regions(scheme: str = "binary") -> Regions:
    """r1 - r2 - r3 - r4 - r5, one piece per region, each adjacent to its neighbours."""
    adjacency = {
        r: frozenset(LINE[j] for j in (i - 1, i + 1) if 0 <= j < len(LINE))
        for i, r in enumerate(LINE)
    }
    encoding = make_encoding(LINE, "onehot" if scheme == "onehot" else "binary")
    return Regions(encoding, {r: (r,) for r in LINE}, adjacency)


def compile_text(
    text: str,
    *,
    sensors: Sequence[str] = ("person", "fire"),
    actions: Sequence[str] = ("pick_up", "radio"),
    customs: Sequence[str] = ("carrying",),
    regions: Regions | None = None,
    file: str = "test.txt",
) -> CompiledSpec:
    """Compile structured-English ``text`` over the reference setup (no map file needed)."""
    project = Project(
        name="test",
        sensors=tuple(sensors),
        actions=tuple(Action(a) for a in actions),
        customs=tuple(customs),
        source=SourceText.of(text, file),
        options=Options(),
    )
    return lower_project(project, regions if regions is not None else line_regions())


def _split(f: Formula) -> list[Formula]:
    return list(f.args) if isinstance(f, And) else [f]


def normalise(parts: Iterable[tuple[Part, Formula]]) -> set[tuple[Part, Formula]]:
    """Conjuncts as a set, ``next`` pushed to variables, init/safety conjunctions split."""
    result: set[tuple[Part, Formula]] = set()
    for part, formula in parts:
        f = push_next(formula)
        items = [f] if part.endswith("liveness") else _split(f)
        result.update((part, item) for item in items)
    return result


def reference(part: Part, ltl: str) -> set[tuple[Part, Formula]]:
    """The conjuncts of one "=> Part: formula" line of the reference, parsed and normalised."""
    side = "env" if part.startswith("env") else "sys"
    conjuncts = parse_ltl(ltl, default="init")
    parts: list[tuple[Part, Formula]] = []
    for kind, formula in conjuncts:
        name = f"{side}_{kind}" if kind != "init" else f"{side}_init"
        assert name == part, (name, part, ltl)
        parts.append((part, formula))
    return normalise(parts)


def sentence_conjuncts(compiled: CompiledSpec) -> set[tuple[Part, Formula]]:
    """The normalised conjuncts of the user's sentences (generated constraints left out)."""
    return normalise(
        (part, c.formula) for part, c in compiled.game.conjuncts() if c.origin.kind == "sentence"
    )


# --------------------------------------------------------------------------- slugsin reader


def parse_prefix(text: str) -> Formula:
    """A slugsin prefix formula (``!``, ``&``, ``|``, ``^``, ``1``, ``0``, ``x'``)."""
    tokens = text.split()
    pos = 0

    def go() -> Formula:
        nonlocal pos
        token = tokens[pos]
        pos += 1
        if token == "!":
            return Not(go())
        if token in ("&", "|"):
            a, b = go(), go()
            return And((a, b)) if token == "&" else Or((a, b))
        if token == "^":
            a, b = go(), go()
            return Or((And((a, Not(b))), And((Not(a), b))))
        if token in ("1", "0"):
            return Const(token == "1")
        if token.endswith("'"):
            return Next(Var(token[:-1]))
        return Var(token)

    result = go()
    assert pos == len(tokens), f"trailing tokens in {text!r}"
    return result


def read_slugsin(text: str) -> dict[str, list[str]]:
    """Section name -> its non-comment lines."""
    sections: dict[str, list[str]] = {}
    current = None
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if stripped.startswith("[") and stripped.endswith("]"):
            current = stripped[1:-1]
            sections[current] = []
            continue
        assert current is not None, line
        sections[current].append(stripped)
    return sections


def equivalent(a: Formula, b: Formula, samples: int = 64) -> bool:
    """Whether two formulas agree on every valuation (all of them when few, else random ones)."""
    names = sorted({n for n, _ in variables(a) | variables(b)})
    rng = random.Random(7)
    if len(names) * 2 <= 12:
        valuations: Iterable[tuple[bool, ...]] = itertools.product(
            (False, True), repeat=2 * len(names)
        )
    else:
        valuations = (
            tuple(rng.random() < 0.5 for _ in range(2 * len(names))) for _ in range(samples)
        )
    for values in valuations:
        cur = dict(zip(names, values[: len(names)], strict=True))
        nxt = dict(zip(names, values[len(names) :], strict=True))
        if evaluate(a, cur, nxt) != evaluate(b, cur, nxt):
            return False
    return True


def game_parts(game: GR1Game, part: Part) -> list[Formula]:
    return [c.formula for c in game.part(part)]
