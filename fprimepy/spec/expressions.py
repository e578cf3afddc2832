"""Formulas and conditions of structured English to :mod:`fprimepy.logic` formulas.

Where ``next`` goes is decided by a :data:`Prime` function: given the kind of a proposition
(sensor or robot) it says whether the proposition is read in the next state. Present-tense phrases
read the next state, past-tense phrases and bare formulas the current one (``ltlmop.md`` §1.4,
"Condition phrases"); ``start of P`` is ``!P & next(P)``, ``end of P`` is ``P & !next(P)``.
"""

from __future__ import annotations

import difflib
import itertools
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, Literal

from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import (
    FALSE,
    TRUE,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Var,
    conj,
    disj,
)
from fprimepy.spec import ast
from fprimepy.spec.groups import GroupTable, walk
from fprimepy.spec.regions import Regions

__all__ = (
    "MEMORY",
    "NEXT",
    "NOW",
    "ExpressionLowering",
    "Kind",
    "Prime",
    "Vocabulary",
    "locative_key",
)

Kind = Literal["sensor", "robot"]
Prime = Callable[[Kind], bool]

NOW: Prime = lambda kind: False  # noqa: E731
NEXT: Prime = lambda kind: True  # noqa: E731
MEMORY: Prime = lambda kind: kind == "sensor"  # noqa: E731

NEAR_DEFAULT = 50.0


def locative_key(node: ast.Near | ast.Between) -> str:
    """LTLMoP's name of a locative region: ``near$R$50``, ``between$A$and$B$``."""
    if isinstance(node, ast.Between):
        return f"between${node.first}$and${node.second}$"
    distance = NEAR_DEFAULT if node.distance is None else node.distance
    text = f"{int(distance)}" if float(distance).is_integer() else f"{distance}"
    return f"near${node.region}${text}"


@dataclass(frozen=True)
class Vocabulary:
    """The propositions a specification may use."""

    sensors: tuple[str, ...]
    actions: tuple[str, ...]
    customs: tuple[str, ...]
    regions: Regions | None = None
    map_file: str | None = None
    #: propositions listed but disabled (``name, 0`` in a ``.spec``)
    disabled: tuple[str, ...] = ()

    @property
    def robot(self) -> tuple[str, ...]:
        return self.actions + self.customs


@dataclass
class ExpressionLowering:
    """Translates expressions and conditions; collects warnings. Subclassed per sentence kind."""

    vocabulary: Vocabulary
    groups: GroupTable
    file: str | None = None
    internal: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    _source: str = ""

    # ------------------------------------------------------------------ errors
    def _error(self, message: str, pos: ast.Pos) -> InputError:
        return InputError(
            message, Location(self.file, pos.line, pos.column), source_line=self._source
        )

    def _warn(self, message: str, pos: ast.Pos) -> None:
        self.warnings.append(f"{Location(self.file, pos.line, pos.column)}: warning: {message}")

    def _unknown(self, node: ast.Name, region_context: bool) -> InputError:
        v = self.vocabulary
        if node.name in v.disabled:
            return self._error(
                f"{node.name!r} is disabled in the project ('{node.name}, 0'): enable it to use it",
                node.pos,
            )
        known = [*v.sensors, *v.robot, *self.internal, *self.groups.names()]
        regions = [r for r in v.regions.names if "$" not in r] if v.regions is not None else []
        candidates = regions if region_context else known + regions
        close = difflib.get_close_matches(node.name, candidates, n=1) or difflib.get_close_matches(
            node.name, known + regions, n=1
        )
        hint = f"; did you mean {close[0]!r}?" if close else ""
        if v.regions is not None and node.name in v.regions.excluded:
            return self._error(
                f"{node.name!r} is an obstacle or the boundary of the map, not a region the "
                "robot can be in",
                node.pos,
            )
        if region_context:
            where = f"the map {v.map_file}" if v.map_file else "the map"
            if v.regions is None:
                return self._error(
                    f"region {node.name!r}: this project has no map, so it has no regions", node.pos
                )
            if not close and len(regions) <= 12:
                hint = f" (its regions: {', '.join(regions)})"
            return self._error(f"region {node.name!r} is not in {where}{hint}", node.pos)
        return self._error(f"unknown proposition {node.name!r}{hint}", node.pos)

    # ------------------------------------------------------------------ names
    def kind_of(self, name: str) -> str | None:
        v = self.vocabulary
        if name in v.sensors:
            return "sensor"
        if name in v.robot or name in self.internal:
            return "robot"
        if v.regions is not None and name in v.regions.mapping and name != "others":
            return "region"
        if name in self.groups.groups:
            return "group"
        return None

    def _names(
        self, e: ast.Expr | ast.Requirement
    ) -> list[tuple[ast.Name | ast.Near | ast.Between, Kind]]:
        """The propositions of ``e`` in order, with whether each is a sensor or a robot one.

        A group stands for its members, which may be groups: the expansion is iterative, reads
        each group once (a later use adds no new name) and refuses groups that contain each other
        (``Group g1 is g2``, ``Group g2 is g1``), naming the cycle.
        """
        result: list[tuple[ast.Name | ast.Near | ast.Between, Kind]] = []
        active: list[str] = []  # the groups being expanded, outermost first
        done: set[str] = set()
        stack: list[tuple[Iterator[Any], str | None]] = [(walk(e), None)]

        def enter(group: str, node: ast.Name | ast.Quantified) -> None:
            if group in active:
                cycle = " -> ".join([*active[active.index(group) :], group])
                pos = node.group_pos or node.pos if isinstance(node, ast.Quantified) else node.pos
                raise InputError(
                    f"group {group!r} contains itself: {cycle}",
                    Location(self.file, pos.line, pos.column),
                )
            if group in done:
                return
            active.append(group)
            members = self.groups.groups[group]
            stack.append((itertools.chain.from_iterable(walk(m) for m in members), group))

        while stack:
            nodes, group = stack[-1]
            node = next(nodes, None)
            if node is None:
                stack.pop()
                if group is not None:
                    active.pop()
                    done.add(group)
            elif isinstance(node, ast.Near | ast.Between):
                result.append((node, "robot"))
            elif isinstance(node, ast.Name):
                kind = self.kind_of(node.name)
                if kind == "sensor":
                    result.append((node, "sensor"))
                elif kind in ("robot", "region"):
                    result.append((node, "robot"))
                elif kind == "group":
                    enter(node.name, node)
            elif isinstance(node, ast.Quantified) and node.group in self.groups.groups:
                enter(node.group, node)
        return result

    def _name(self, node: ast.Name, prime: Prime, region_context: bool = False) -> Formula:
        kind = self.kind_of(node.name)
        if kind == "sensor":
            return Next(Var(node.name)) if prime("sensor") else Var(node.name)
        if kind == "robot":
            return Next(Var(node.name)) if prime("robot") else Var(node.name)
        if kind == "region":
            assert self.vocabulary.regions is not None
            return self.vocabulary.regions.region(node.name, prime("robot"))
        if kind == "group":
            raise self._error(
                f"{node.name!r} is a group: write 'any {node.name}' or 'all {node.name}'", node.pos
            )
        raise self._unknown(node, region_context)

    def _locative(self, node: ast.Near | ast.Between, prime: Prime) -> Formula:
        regions = self.vocabulary.regions
        key = locative_key(node)
        if regions is None or key not in regions.mapping:
            raise self._error(
                f"the locative region {key!r} is not in the decomposed map "
                "(locatives need a map and 'decompose: true')",
                node.pos,
            )
        return regions.region(key, prime("robot"))

    # ------------------------------------------------------------------ formulas
    def expr(
        self,
        e: ast.Expr,
        prime: Prime,
        *,
        env_safety: bool = False,
        region: bool = False,
        liveness: bool = False,
    ) -> Formula:
        """``e`` as a formula; ``prime`` says which kinds of proposition are read next-state."""

        def go(node: ast.Expr, prime: Prime) -> Formula:
            match node:
                case ast.Name():
                    return self._name(node, prime, region)
                case ast.BoolConst(value):
                    return TRUE if value else FALSE
                case ast.Not(arg):
                    return Not(go(arg, prime))
                case ast.And(args):
                    return conj(go(a, prime) for a in args)
                case ast.Or(args):
                    return disj(go(a, prime) for a in args)
                case ast.Implies(lhs, rhs):
                    return Implies(go(lhs, prime), go(rhs, prime))
                case ast.Iff(lhs, rhs):
                    return Iff(go(lhs, prime), go(rhs, prime))
                case ast.NextOf(arg):
                    return go(arg, NEXT)
                case ast.Quantified(quantifier, group):
                    members = self.groups.members(
                        group, node.group_pos or node.pos, self.file, self._source
                    )
                    parts = [go(m, prime) for m in members]
                    return disj(parts) if quantifier == "any" else conj(parts)
                case ast.Corresponding():
                    raise self._error(
                        "'the corresponding' needs an 'each' or 'any' group", node.pos
                    )
                case ast.Near() | ast.Between():
                    return self._locative(node, prime)
                case ast.Tensed(tense, kind, negated, body):
                    inner = self._tense(tense, prime, env_safety, liveness, body)
                    formula = self.expr(
                        body,
                        inner,
                        env_safety=env_safety,
                        region=kind == "region",
                        liveness=liveness,
                    )
                    return Not(formula) if negated else formula
                case ast.Edge(kind, prop):
                    return self._edge(node, kind, prop, env_safety, liveness)

        return go(e, prime)

    def _tense(
        self, tense: str, default: Prime, env_safety: bool, liveness: bool, body: ast.Expr
    ) -> Prime:
        if tense == "bare":
            return default
        if tense == "past" or liveness:
            return NOW
        if env_safety:
            robots = [n for n, k in self._names(body) if k == "robot"]
            if robots:
                first = robots[0]
                label = first.name if isinstance(first, ast.Name) else locative_key(first)
                self._warn(
                    f"{label} is a robot proposition and should be in the past tense in an "
                    "environment safety requirement; it is read in the current state",
                    first.pos,
                )
            return MEMORY
        return NEXT

    def _edge(
        self, node: ast.Edge, kind: str, prop: ast.Expr, env_safety: bool, liveness: bool
    ) -> Formula:
        if liveness:
            raise self._error(
                f"'{kind} of' cannot be used in a liveness requirement (it compares two states)",
                node.pos,
            )
        names = self._names(prop)
        if env_safety and any(k == "robot" for _, k in names):
            raise self._error(
                f"'{kind} of' a robot proposition cannot be used in an environment assumption",
                node.pos,
            )
        now = self.expr(prop, NOW)
        nxt = self.expr(prop, NEXT)
        if kind == "start":
            return conj([Not(now), nxt])
        return conj([now, Not(nxt)])

    def _only(self, e: ast.Expr, kind: str, where: str) -> None:
        for node in walk(e):
            if isinstance(node, ast.Name):
                k = self.kind_of(node.name)
                if k is None:
                    raise self._unknown(node, kind == "region")
                if k == "group":
                    continue
                if kind == "sensor" and k != "sensor":
                    raise self._error(
                        f"{node.name!r} is not a sensor, so it cannot be in {where}", node.pos
                    )
                if kind == "region" and k != "region":
                    raise self._error(
                        f"{node.name!r} is not a region, so it cannot be in {where}", node.pos
                    )
                if kind == "robot" and k != "robot":
                    raise self._error(
                        f"{node.name!r} is not an action or a custom, so it cannot be in {where}",
                        node.pos,
                    )

    def _target(self, target: ast.Expr) -> str:
        if not isinstance(target, ast.Name):
            raise self._error("the memory proposition must be one action or custom", _pos(target))
        kind = self.kind_of(target.name)
        if kind == "sensor":
            raise self._error(
                f"{target.name!r} is a sensor: only actions and customs can be set, reset or "
                "toggled",
                target.pos,
            )
        if kind == "region":
            raise self._error(
                f"{target.name!r} is a region: only actions and customs can be set, reset or "
                "toggled",
                target.pos,
            )
        if kind is None:
            raise self._unknown(target, False)
        if kind == "group":
            raise self._error(f"{target.name!r} is a group: write 'each {target.name}'", target.pos)
        return target.name


def _pos(e: ast.Expr) -> ast.Pos:
    return e.pos
