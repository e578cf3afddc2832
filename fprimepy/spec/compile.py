"""Project -> :class:`CompiledSpec`: map decomposition, parsing, lowering, generated constraints.

The game's variables: env = sensors; sys = actions, customs, internal memories, region bits
(``reference/ltlmop.md`` §2.3 order). Besides the user's sentences the game holds what LTLMoP adds
to every specification (§1.6): the topology (from each piece go to itself or an adjacent piece,
in next-state bits, ``Origin(kind="topology")``), and valid region codes initially and in every
next state (``Origin(kind="region")``; for one-hot: exactly one region).
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from rich.console import Console, ConsoleOptions, RenderResult
from rich.table import Table

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import And, Formula, Iff, Implies, Next, Not, Or, Var, variables
from fprimepy.logic.game import PARTS, Conjunct, GR1Game, Origin, Part
from fprimepy.spec import ast
from fprimepy.spec.formulas import push_next
from fprimepy.spec.groups import expand_sentences, walk
from fprimepy.spec.infix import TemporalKind, parse_ltl
from fprimepy.spec.lowering import SentenceLowering, Vocabulary, locative_key
from fprimepy.spec.parser import parse_sentence, sentence_lines
from fprimepy.spec.project import Project, load_project
from fprimepy.spec.regions import Regions, make_encoding

__all__ = ("CompiledSpec", "SentenceInfo", "compile_path", "compile_project", "lower_project")


@dataclass(frozen=True)
class SentenceInfo:
    """One line of the specification and the conjuncts it became."""

    file: str | None
    line: int
    text: str
    kind: str
    conjuncts: tuple[tuple[Part, Formula], ...]


@dataclass(frozen=True)
class CompiledSpec:
    """The GR(1) game of a project, with the decomposition and the sentence table."""

    game: GR1Game
    project: Project
    decomposition: Any | None = None
    sentences: tuple[SentenceInfo, ...] = ()
    warnings: tuple[str, ...] = ()
    internal: tuple[str, ...] = ()

    def sentence_at(self, line: int) -> SentenceInfo | None:
        return next((s for s in self.sentences if s.line == line), None)

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        game = self.game
        props = Table(title=f"{self.project.name}: propositions", show_edge=False)
        props.add_column("kind")
        props.add_column("names")
        props.add_row("sensors", ", ".join(self.project.sensors) or "-")
        props.add_row(
            "actions",
            ", ".join(f"{a.name} ({a.kind})" for a in self.project.actions) or "-",
        )
        props.add_row("customs", ", ".join(self.project.customs) or "-")
        if self.internal:
            props.add_row("memories", ", ".join(self.internal))
        enc = game.region_encoding
        if enc is not None:
            props.add_row("regions", ", ".join(self._region_names()) or "-")
            props.add_row("pieces", ", ".join(enc.regions))
            props.add_row(f"encoding ({enc.scheme})", ", ".join(enc.bits) or "-")
        yield props
        parts = Table(title="conjuncts per part", show_edge=False)
        parts.add_column("part")
        parts.add_column("sentences", justify="right")
        parts.add_column("generated", justify="right")
        for p in PARTS:
            user = sum(1 for c in game.part(p) if c.origin.kind == "sentence")
            parts.add_row(p, str(user), str(len(game.part(p)) - user))
        yield parts
        yield from self.warnings

    def _region_names(self) -> list[str]:
        if self.decomposition is None:
            return []
        return [r for r in self.decomposition.mapping if r != "others" and "$" not in r]


# ----------------------------------------------------------------------------- the map


def _maps() -> Any:
    return importlib.import_module("fprimepy.maps")


def _locatives(nodes: Iterable[Any]) -> list[ast.Near | ast.Between]:
    found: dict[str, ast.Near | ast.Between] = {}
    for node in nodes:
        if isinstance(node, ast.Near | ast.Between):
            found.setdefault(locative_key(node), node)
    return list(found.values())


def _decompose(project: Project, locatives: list[ast.Near | ast.Between]) -> tuple[Any, Regions]:
    maps = _maps()
    assert project.map_path is not None
    region_map = maps.load_map(project.map_path)
    if locatives:
        if not project.options.decompose:
            first = locatives[0]
            raise InputError(
                "locative phrases (near, within, between) need 'decompose: true'",
                Location(project.source.file, first.pos.line, first.pos.column),
                source_line=project.source.line(first.pos.line),
            )
        added = []
        for node in locatives:
            try:
                if isinstance(node, ast.Between):
                    added.append(maps.between(region_map, node.first, node.second))
                elif node.distance is None:
                    added.append(maps.near(region_map, node.region))
                else:
                    added.append(maps.within(region_map, node.region, node.distance))
            except InputError as exc:
                raise InputError(
                    exc.message,
                    Location(project.source.file, node.pos.line, node.pos.column),
                    source_line=project.source.line(node.pos.line),
                ) from None
        region_map = region_map.with_regions(*added)
    if project.options.decompose:
        decomposition = maps.decompose(region_map, convexify=project.options.convexify)
    else:
        decomposition = maps.as_pieces(region_map)
    pieces = [p.name for p in decomposition.pieces]
    graph = decomposition.adjacency
    adjacency = {p: frozenset(graph.neighbors(p)) if p in graph else frozenset() for p in pieces}
    mapping = {k: tuple(v) for k, v in decomposition.mapping.items()}
    regions = Regions(make_encoding(pieces, project.options.region_encoding), mapping, adjacency)
    return decomposition, regions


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


def _resolver(vocabulary: Vocabulary) -> Any:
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
        import difflib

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


def _raw_ltl(project: Project, vocabulary: Vocabulary) -> list[SentenceInfo]:
    """LTLMoP's ``parser: ltl``: assumptions above a line of dashes, guarantees below."""
    file = project.source.file
    resolve = _resolver(vocabulary)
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


def _gr1(project: Project, vocabulary: Vocabulary) -> list[SentenceInfo]:
    assert project.gr1 is not None
    file = project.file
    resolve = _resolver(vocabulary)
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


# ----------------------------------------------------------------------------- checks


def _check_shape(part: Part, f: Formula, env_vars: set[str], info: SentenceInfo) -> None:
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
        raise InputError(problem, Location(info.file, info.line, 1), source_line=info.text)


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
    parsed = _parse(project) if parser == "structured" else []
    decomposition: Any | None = None
    regions: Regions | None = None
    if project.map_path is not None:
        decomposition, regions = _decompose(project, _locatives(walk(tuple(parsed))))
    return lower_project(project, regions, decomposition, parsed)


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
    if parsed is None:
        parsed = _parse(project) if parser == "structured" else []
    vocabulary = Vocabulary(
        sensors=project.sensors,
        actions=project.action_names,
        customs=project.customs,
        regions=regions,
        map_file=str(project.map_path) if project.map_path else None,
    )
    warnings: list[str] = []
    internal: list[str] = []
    if parser == "structured":
        infos, lowering = _structured(project, vocabulary, parsed)
        warnings.extend(lowering.warnings)
        internal = list(lowering.internal)
    elif parser == "ltl":
        infos = _raw_ltl(project, vocabulary)
    else:
        infos = _gr1(project, vocabulary)

    env_vars = set(project.sensors)
    parts: dict[Part, list[Conjunct]] = {p: [] for p in PARTS}
    for info in infos:
        for part, formula in info.conjuncts:
            _check_shape(part, formula, env_vars, info)
            if _nested_next(formula):
                raise InputError(
                    "'next' inside 'next' is not GR(1)",
                    Location(info.file, info.line, 1),
                    source_line=info.text,
                )
            origin = Origin("sentence", info.file, info.line, info.text)
            parts[part].append(Conjunct(push_next(formula), origin))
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
    )


def _add_region_constraints(parts: dict[Part, list[Conjunct]], regions: Regions) -> None:
    if len(regions.pieces) > 1:
        for text, formula in regions.topology():
            parts["sys_safety"].append(Conjunct(push_next(formula), Origin("topology", text=text)))
    needs_valid = regions.encoding.scheme == "onehot" or 2 ** len(regions.encoding.bits) > len(
        regions.pieces
    )
    if needs_valid:
        what = "exactly one piece" if regions.encoding.scheme == "onehot" else "a valid region code"
        parts["sys_init"].append(
            Conjunct(regions.valid(False), Origin("region", text=f"start in {what}"))
        )
        parts["sys_safety"].append(
            Conjunct(push_next(regions.valid(True)), Origin("region", text=f"always in {what}"))
        )


def compile_path(path: str) -> CompiledSpec:
    """:func:`compile_project` of :func:`~fprimepy.spec.project.load_project` ``(path)``."""
    return compile_project(load_project(path))
