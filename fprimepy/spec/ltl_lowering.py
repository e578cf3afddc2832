"""Raw LTL (LTLMoP's ``parser: ltl``, ``ltlmop.md`` §1.9) and GR(1) YAML parts to conjuncts.

Names are sensors, actions, customs (``e.``/``s.`` prefixes allowed), region names (the
disjunction of their pieces' codes), region bits, and LTLMoP's ``STAY_THERE`` macro.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable

from fprimepy.errors import InputError, Location
from fprimepy.formats.infix import TemporalKind, parse_ltl
from fprimepy.logic.formula import Formula, Var
from fprimepy.logic.game import Part
from fprimepy.spec.lowering import Vocabulary
from fprimepy.spec.project import Project
from fprimepy.spec.results import SentenceInfo

__all__ = ("lower_gr1", "lower_raw_ltl", "resolver")


def resolver(vocabulary: Vocabulary) -> Callable[[str, int], Formula]:
    regions = vocabulary.regions

    def resolve(name: str, column: int) -> Formula:
        bare = name[2:] if name[:2] in ("e.", "s.") else name
        if bare in vocabulary.sensors or bare in vocabulary.robot:
            return Var(bare)
        if regions is not None and bare in regions.mapping and bare != "others":
            return regions.region(bare)
        if regions is not None and bare == "STAY_THERE":
            return regions.stay()
        if regions is not None and bare.startswith("bit") and bare in regions.encoding.bits:
            return Var(bare)
        known = [*vocabulary.sensors, *vocabulary.robot, *(regions.names if regions else ())]
        close = difflib.get_close_matches(bare, known, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"unknown proposition {bare!r}{hint}")

    return resolve


_KIND_TO_PART: dict[tuple[str, TemporalKind], Part] = {
    ("env", "init"): "env_init",
    ("env", "safety"): "env_safety",
    ("env", "liveness"): "env_liveness",
    ("sys", "init"): "sys_init",
    ("sys", "safety"): "sys_safety",
    ("sys", "liveness"): "sys_liveness",
}


def lower_raw_ltl(project: Project, vocabulary: Vocabulary) -> list[SentenceInfo]:
    """LTLMoP's ``parser: ltl``: assumptions above a line of dashes, guarantees below."""
    file = project.source.file
    resolve = resolver(vocabulary)
    side = "env"
    infos = []
    lines = [(n, t) for n, t in project.source.lines if t.strip() and not t.strip().startswith("#")]
    if not any(set(t.strip()) == {"-"} for _, t in lines):
        side = "sys"
    for number, text in lines:
        stripped = text.strip()
        if set(stripped) == {"-"}:
            side = "sys"
            continue
        column = len(text) - len(text.lstrip()) + 1
        body = stripped.rstrip("&").rstrip()
        conjuncts = parse_ltl(
            body, file=file, line=number, column=column, resolve=resolve, source_line=text
        )
        infos.append(
            SentenceInfo(
                file,
                number,
                stripped,
                "ltl",
                tuple((_KIND_TO_PART[(side, kind)], f) for kind, f in conjuncts),
            )
        )
    return infos


def lower_gr1(project: Project, vocabulary: Vocabulary) -> list[SentenceInfo]:
    assert project.gr1 is not None
    file = project.file
    resolve = resolver(vocabulary)
    raw_lines = project.path.read_text(encoding="utf-8").splitlines() if project.path else []
    infos = []
    for key, items in project.gr1.items():
        part: Part = key  # type: ignore[assignment]
        kind = key.split("_")[1]
        expected: TemporalKind = "init" if kind == "init" else kind  # type: ignore[assignment]
        for text, line, column in items:
            source = raw_lines[line - 1] if 0 < line <= len(raw_lines) else text
            conjuncts = parse_ltl(
                text,
                file=file,
                line=line,
                column=column,
                resolve=resolve,
                source_line=source,
                default=expected,
            )
            for k, _ in conjuncts:
                if k != expected:
                    raise InputError(
                        f"a {k} formula cannot be in {key}",
                        Location(file, line, column),
                        source_line=source,
                    )
            infos.append(
                SentenceInfo(file, line, text, "gr1", tuple((part, f) for _, f in conjuncts))
            )
    return infos
