"""Project -> :class:`CompiledSpec`: map decomposition, parsing, lowering, generated constraints.

The game's variables: env = sensors; sys = actions, customs, internal memories, region bits
(``reference/ltlmop.md`` §2.3 order). Besides the user's sentences the game holds what LTLMoP adds
to every specification (§1.6): the topology (from each piece go to itself or an adjacent piece,
in next-state bits, ``Origin(kind="topology")``), and valid region codes initially and in every
next state (``Origin(kind="region")``; for one-hot: exactly one region).
"""

from __future__ import annotations

import os
from dataclasses import replace
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import And, Formula, Iff, Implies, Next, Not, Or, variables
from fprimepy.logic.game import PARTS, Conjunct, GR1Game, Origin, Part
from fprimepy.spec import ast
from fprimepy.spec.formulas import push_next
from fprimepy.spec.groups import expand_sentences, walk
from fprimepy.spec.loading import load_project
from fprimepy.spec.lowering import SentenceLowering, Vocabulary
from fprimepy.spec.ltl_lowering import lower_gr1, lower_raw_ltl
from fprimepy.spec.map_regions import decompose_project, locatives
from fprimepy.spec.parser import keywords, parse_sentence, sentence_lines
from fprimepy.spec.project import Project
from fprimepy.spec.regions import Regions
from fprimepy.spec.results import CompiledSpec, SentenceInfo

__all__ = ("CompiledSpec", "SentenceInfo", "compile_path", "compile_project", "lower_project")


# ----------------------------------------------------------------------------- lowering


def _structured(
    project: Project, vocabulary: Vocabulary, parsed: list[ast.Sentence]
) -> tuple[list[SentenceInfo], SentenceLowering]:
    file = project.source.file
    sources = dict(project.source.lines)
    expansions, table = expand_sentences(parsed, sources, file)
    lowering = SentenceLowering(vocabulary, table, file)
    by_line: dict[int, list[tuple[Part, Formula]]] = {}
    for x in expansions:
        line = x.sentence.pos.line
        lowered = lowering.sentence(x.sentence, sources.get(line, ""))
        by_line.setdefault(line, []).extend((lw.part, lw.formula) for lw in lowered)
    infos = [
        SentenceInfo(
            file,
            s.pos.line,
            sources.get(s.pos.line, "").strip(),
            type(s).__name__,
            tuple(by_line.get(s.pos.line, ())),
        )
        for s in parsed
    ]
    return infos, lowering


# ----------------------------------------------------------------------------- checks


def _check_shape(
    part: Part, f: Formula, env_vars: set[str], info: SentenceInfo, source: str
) -> None:
    """GR(1) shape: no ``next`` in initial or liveness parts, none of sys vars in env safety."""
    primed = {name for name, p in variables(f) if p}
    problem = None
    if primed and part in ("env_init", "sys_init", "env_liveness", "sys_liveness"):
        problem = f"'next' cannot be used in {part.replace('_', ' ')} (here: {sorted(primed)[0]})"
    elif part == "env_safety":
        sys_primed = sorted(primed - env_vars)
        if sys_primed:
            problem = (
                f"an environment assumption cannot constrain the robot's next value "
                f"({sys_primed[0]})"
            )
    if problem is not None:
        raise InputError(problem, Location(info.file, info.line, 1), source_line=source)


def _nested_next(f: Formula) -> bool:
    """Whether ``f`` has a ``next`` inside a ``next`` (not GR(1))."""
    match f:
        case Next(arg):
            return any(primed for _, primed in variables(arg))
        case Not(arg):
            return _nested_next(arg)
        case And(args) | Or(args):
            return any(_nested_next(a) for a in args)
        case Implies(lhs, rhs) | Iff(lhs, rhs):
            return _nested_next(lhs) or _nested_next(rhs)
    return False


# ----------------------------------------------------------------------------- compile


def compile_project(project: Project) -> CompiledSpec:
    """The GR(1) game of ``project``.

    Raises:
        InputError: for any error in the specification or the map, with file, line and column.
    """
    parser = project.options.parser
    if parser == "slurp":
        raise InputError(
            "the slurp parser needs LTLMoP's remote natural-language server and is not "
            "supported; rewrite the sentences in structured English",
            Location(project.file),
        )
    check_names(project)
    parsed = _parse(project) if parser == "structured" else []
    decomposition: Any | None = None
    regions: Regions | None = None
    if project.map_path is not None:
        decomposition, regions = decompose_project(project, locatives(walk(tuple(parsed))))
    return lower_project(project, regions, decomposition, parsed)


def _a(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"


def check_names(project: Project, regions: Regions | None = None) -> None:
    """Every proposition name is declared once, is not a keyword and is not a region name.

    Raises:
        InputError: naming the project file and the clashing name.
    """
    seen: dict[str, str] = {}
    reserved = keywords() if project.options.parser == "structured" else frozenset()
    for kind, names in (
        ("sensor", project.sensors),
        ("action", project.action_names),
        ("custom", project.customs),
    ):
        for name in names:
            if name in seen:
                raise InputError(
                    f"{name!r} is declared twice (as {_a(seen[name])} and as {_a(kind)})",
                    Location(project.file),
                )
            if name.lower() in reserved:
                raise InputError(
                    f"the {kind} {name!r} is a keyword of structured English; rename it",
                    Location(project.file),
                )
            seen[name] = kind
    if regions is not None:
        variables = regions.encoding.bits
        for name in variables:
            if name in seen:
                raise InputError(
                    f"{name!r} is both {_a(seen[name])} and a region variable of the game; "
                    "rename it",
                    Location(project.file),
                )
        for name in regions.names:
            if name in seen:
                raise InputError(
                    f"{name!r} is both {_a(seen[name])} and a region of the map; rename one",
                    Location(project.file),
                )
            if name.lower() in reserved:
                raise InputError(
                    f"the region {name!r} is a keyword of structured English; rename it",
                    Location(project.file),
                )


def _shown(project: Project) -> str | None:
    """The map file as the project names it (relative to the project's folder)."""
    if project.map_path is None:
        return None
    if project.path is not None:
        try:
            return str(project.map_path.relative_to(project.path.parent))
        except ValueError:
            return str(project.map_path)
    return str(project.map_path)


def _parse(project: Project) -> list[ast.Sentence]:
    return [
        parse_sentence(sl.text, sl.line, project.source.file)
        for sl in sentence_lines(project.source.lines)
    ]


def lower_project(
    project: Project,
    regions: Regions | None,
    decomposition: Any | None = None,
    parsed: list[ast.Sentence] | None = None,
) -> CompiledSpec:
    """The game of ``project`` over the given pieces (``regions``), without reading its map.

    :func:`compile_project` calls this after decomposing the map; it is also the way to compile
    sentences over a hand-made set of pieces.
    """
    parser = project.options.parser
    check_names(project, regions)
    if parsed is None:
        parsed = _parse(project) if parser == "structured" else []
    vocabulary = Vocabulary(
        sensors=project.sensors,
        actions=project.action_names,
        customs=project.customs,
        regions=regions,
        map_file=_shown(project),
        disabled=project.disabled,
    )
    warnings: list[str] = []
    internal: list[str] = []
    if parser == "structured":
        infos, lowering = _structured(project, vocabulary, parsed)
        warnings.extend(lowering.warnings)
        internal = list(lowering.internal)
    elif parser == "ltl":
        infos = lower_raw_ltl(project, vocabulary)
    else:
        infos = lower_gr1(project, vocabulary)

    env_vars = set(project.sensors)
    parts: dict[Part, list[Conjunct]] = {p: [] for p in PARTS}
    for info in infos:
        source = project.source.line(info.line) or info.text
        for part, formula in info.conjuncts:
            if _nested_next(formula):
                raise InputError(
                    "'next' inside 'next' is not GR(1)",
                    Location(info.file, info.line, 1),
                    source_line=source,
                )
            _check_shape(part, formula, env_vars, info, source)
    infos = [
        replace(info, conjuncts=tuple((p, push_next(f)) for p, f in info.conjuncts))
        for info in infos
    ]
    for info in infos:
        origin = Origin("sentence", info.file, info.line, info.text)
        for part, formula in info.conjuncts:
            parts[part].append(Conjunct(formula, origin))
    if regions is not None:
        _add_region_constraints(parts, regions)
    sys_vars = (*project.action_names, *project.customs, *internal)
    if regions is not None:
        sys_vars = (*sys_vars, *regions.encoding.bits)
    used = {name for cs in parts.values() for c in cs for name, _ in variables(c.formula)}
    unused = [
        n for n in (*project.sensors, *project.action_names, *project.customs) if n not in used
    ]
    if unused:
        warnings.append(
            f"{project.source.file or project.file or '<spec>'}: warning: these propositions "
            f"seem to be unused: {', '.join(unused)}"
        )
    game = GR1Game(
        env_vars=tuple(project.sensors),
        sys_vars=tuple(sys_vars),
        region_encoding=regions.encoding if regions is not None else None,
        name=project.name,
        **{p: tuple(cs) for p, cs in parts.items()},
    )
    return CompiledSpec(
        game=game,
        project=project,
        decomposition=decomposition,
        sentences=tuple(infos),
        warnings=tuple(warnings),
        internal=tuple(internal),
        regions=regions,
    )


def _add_region_constraints(parts: dict[Part, list[Conjunct]], regions: Regions) -> None:
    # the region formulas are built with ``next`` on variables only (no push_next needed)
    if len(regions.pieces) > 1:
        for text, formula in regions.topology():
            parts["sys_safety"].append(Conjunct(formula, Origin("topology", text=text)))
    needs_valid = regions.encoding.scheme == "onehot" or 2 ** len(regions.encoding.bits) > len(
        regions.pieces
    )
    if needs_valid:
        what = "exactly one piece" if regions.encoding.scheme == "onehot" else "a valid region code"
        parts["sys_init"].append(
            Conjunct(regions.valid(False), Origin("region", text=f"start in {what}"))
        )
        parts["sys_safety"].append(
            Conjunct(regions.valid(True), Origin("region", text=f"always in {what}"))
        )


def compile_path(path: str | os.PathLike[str]) -> CompiledSpec:
    """:func:`compile_project` of :func:`~fprimepy.spec.project.load_project` ``(path)``."""
    return compile_project(load_project(path))
