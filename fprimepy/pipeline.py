"""The mission pipeline: specification → synthesis → diagnosis → verification, with typed results.

The one door from the generator (:mod:`fprimepy.codegen`), the simulator (:mod:`fprimepy.sim`) and
the demonstrations (:mod:`fprimepy.demos`) to the front end (:mod:`fprimepy.spec`), the solver
(:mod:`fprimepy.synth`) and the independent checker (:mod:`fprimepy.verify`), so that none of them
reaches into those packages (``tests/test_layers.py`` holds them to it)::

    compiled = compile_mission("specs/rescap/rescap.yaml")
    mission = synthesize_mission(compiled)  # raises UnrealizableSpec with the diagnosis
    mission.strategy, mission.report        # the automaton, and verify's report on it

A strategy file newer than the specification and its map can be reused instead of solving again
(``reuse=path``), as ``fprimepy generate`` does.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, TypeAlias

from fprimepy.errors import InputError
from fprimepy.formats import read_strategy
from fprimepy.logic import Automaton, PlaceNames, Strategy, SymbolicAutomaton, region_label
from fprimepy.logic.formula import Formula, variables
from fprimepy.logic.game import GR1Game, RegionEncoding
from fprimepy.logic.types import Semantics
from fprimepy.maps import Decomposition
from fprimepy.spec import CompiledSpec, Project, Regions, compile_path, load_project
from fprimepy.spec.readable import readable
from fprimepy.synth import solve
from fprimepy.synth.diagnosis import Diagnosis, diagnose
from fprimepy.verify import VerificationReport, verify, verify_symbolic

__all__ = (
    "EXPLICIT_STATES",
    "EXPLICIT_TRANSITIONS",
    "CompiledSpec",
    "Diagnosis",
    "MissionMap",
    "MissionStrategy",
    "Project",
    "StrategyKind",
    "UnrealizableSpec",
    "compile_mission",
    "goal_sentences",
    "load_project",
    "mission_decomposition",
    "mission_map",
    "synthesize_mission",
)


StrategyKind: TypeAlias = Literal["auto", "explicit", "symbolic"]
"""Which strategy a mission runs: an explicit automaton, a symbolic one (BDDs, stepped at run
time), or ``auto``: explicit unless it would pass :data:`EXPLICIT_STATES` states or
:data:`EXPLICIT_TRANSITIONS` transitions (counted on the symbolic one, which costs a second where
the enumeration would cost minutes)."""

EXPLICIT_STATES = 100_000
EXPLICIT_TRANSITIONS = 500_000


class UnrealizableSpec(InputError):
    """The specification has no strategy; ``diagnosis`` says why (a rich renderable)."""

    def __init__(self, message: str, diagnosis: Diagnosis) -> None:
        super().__init__(message)
        self.diagnosis = diagnosis


@dataclass(frozen=True)
class MissionStrategy:
    """A mission's strategy and where it came from.

    ``reused`` when it was read from a file newer than the specification (then ``report`` is
    ``None``: it was checked when it was written); otherwise ``report`` is the verifier's, or
    ``None`` when verification was switched off.
    """

    compiled: CompiledSpec
    strategy: Strategy
    reused: bool = False
    report: VerificationReport | None = None


def compile_mission(path: str | os.PathLike[str]) -> CompiledSpec:
    """The specification in ``path`` (LTLMoP ``.spec``, YAML project or GR(1) YAML), compiled.

    Raises:
        InputError: the file, its sentences or its map are bad (file:line:col).
    """
    return compile_path(path)


def mission_decomposition(path: str | os.PathLike[str]) -> Decomposition | None:
    """The decomposed map of the mission in ``path`` as its strategy's regions see it (``None``
    for a mission without a map).

    Raises:
        InputError: a bad specification or map.
    """
    decomposition: Decomposition | None = compile_path(path).decomposition
    return decomposition


@dataclass(frozen=True)
class MissionMap:
    """What the simulator's pictures need of a mission besides its strategy: the decomposed map
    (``None`` without a map) and the text of each system goal, by the strategy's rank."""

    decomposition: Decomposition | None
    goals: tuple[str, ...]


def _places_in(formula: Formula, regions: Regions | None) -> list[str]:
    """The regions a goal formula names (piece codes read back as regions), as people write them."""
    if regions is None:
        return []
    names = PlaceNames(regions.mapping)
    found = []
    for name, _ in sorted(variables(readable(formula, regions))):
        if name in regions.mapping:
            found.append(region_label(name))
        elif name in regions.pieces:
            found.append(names.name(name))
    return found


def goal_sentences(compiled: CompiledSpec) -> tuple[str, ...]:
    """The sentence of each system goal, in the order of the strategy's ranks.

    ``line 49: Visit porch``; a sentence that became several goals (``visit all rooms``) names
    the region each of them visits (``... visit all rooms (living)``), or else its place among
    them (``[2/5]``); a mission without goals has the one goal every state meets.
    """
    goals = compiled.game.sys_liveness
    if not goals:
        return ("no goal sentence (every state meets the goal)",)
    origins = [c.origin for c in goals]
    labels = []
    for index, conjunct in enumerate(goals):
        o = conjunct.origin
        if o.kind == "sentence":
            text = f"line {o.line}: {o.text}" if o.line is not None else o.text
        else:
            text = str(o)
        same = [k for k, other in enumerate(origins) if other == o]
        if len(same) > 1:
            places = {k: set(_places_in(goals[k].formula, compiled.regions)) for k in same}
            common = set.intersection(*places.values())
            own = sorted(places[index] - common)
            distinct = len({frozenset(p - common) for p in places.values()}) == len(same)
            if own and distinct:
                text += f" ({', '.join(own)})"
            else:
                text += f" [{same.index(index) + 1}/{len(same)}]"
        labels.append(text)
    return tuple(labels)


def mission_map(path: str | os.PathLike[str]) -> MissionMap:
    """The decomposed map and the goal sentences of the mission in ``path`` (compiled once).

    Raises:
        InputError: a bad specification or map.
    """
    compiled = compile_path(path)
    decomposition: Decomposition | None = compiled.decomposition
    return MissionMap(decomposition, goal_sentences(compiled))


def _newest(compiled: CompiledSpec, spec: Path) -> float:
    project = compiled.project
    sources = [Path(p) for p in (spec, project.spec_path, project.map_path) if p is not None]
    return max((p.stat().st_mtime for p in sources if p.exists()), default=0.0)


def _with_encoding(aut: Automaton, encoding: RegionEncoding | None) -> Automaton:
    if aut.region_encoding is not None or encoding is None:
        return aut
    return Automaton(aut.env_vars, aut.sys_vars, aut.states, aut.initial, encoding, aut.meta)


def synthesize_mission(
    compiled: CompiledSpec,
    *,
    spec: str | os.PathLike[str] | None = None,
    semantics: Semantics | None = None,
    verify_strategy: bool = True,
    reuse: Path | None = None,
    kind: StrategyKind = "auto",
) -> MissionStrategy:
    """Solve the mission's game, diagnose it when it has no strategy, verify the strategy.

    ``spec`` is the file the messages name (default: the project's own); ``semantics`` defaults
    to the project's option. With ``reuse`` (a strategy file, ``.json``, ``.aut`` or
    ``.bdd.json``) newer than the specification and its map, of the ``kind`` asked for, that file
    is read instead of solving. ``kind``: see :data:`StrategyKind`.

    Raises:
        UnrealizableSpec: the game has no strategy (with the diagnosis naming the sentences).
        InputError: the synthesized strategy failed verification (a solver bug, never expected).
    """
    where = Path(spec if spec is not None else (compiled.project.spec_path or "<spec>"))
    semantics = semantics or compiled.project.options.semantics
    game: GR1Game = compiled.game
    if reuse is not None and reuse.exists() and reuse.stat().st_mtime > _newest(compiled, where):
        old = read_strategy(reuse, env_vars=game.env_vars, sys_vars=game.sys_vars)
        if kind == "auto" or (kind == "symbolic") == isinstance(old, SymbolicAutomaton):
            if isinstance(old, Automaton):
                old = _with_encoding(old, game.region_encoding)
            return MissionStrategy(compiled, old, reused=True)
    solution = solve(game, semantics=semantics)
    if not solution.realizable:
        raise UnrealizableSpec(
            f"{where}: the specification has no strategy; nothing was generated",
            diagnose(game, semantics=semantics),
        )
    strategy: Strategy
    if kind == "explicit":
        strategy = solution.strategy()
    else:
        controller = solution.controller()
        small = (
            len(controller) <= EXPLICIT_STATES
            and controller.transition_count <= EXPLICIT_TRANSITIONS
        )
        strategy = solution.strategy() if kind == "auto" and small else controller
    report = None
    if verify_strategy:
        if isinstance(strategy, SymbolicAutomaton):
            report = verify_symbolic(game, strategy, semantics=semantics)
        else:
            report = verify(game, strategy, semantics=semantics)
        if not report.ok:
            raise InputError(f"{where}: the synthesized strategy failed verification: {report}")
    return MissionStrategy(compiled, strategy, report=report)
