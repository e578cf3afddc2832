"""Structured-English sentences to GR(1) conjuncts: what each sentence means.

The formulas are those of LTLMoP's structured parser (``reference/ltlmop.md`` §1.4):

* safety: everything under ``next``; sensor-only -> ``env_safety``, robot-only -> ``sys_safety``,
  both -> an error;
* liveness: no ``next``; the first proposition decides ``env_liveness`` or ``sys_liveness``;
* conditions: a present-tense phrase means the next state (in safety requirements), a past-tense
  phrase or a bare formula the current state; in an environment safety a robot proposition stays
  in the current state (with a warning); in liveness requirements everything is current;
* ``start of P`` = ``!P & next(P)``, ``end of P`` = ``P & !next(P)``;
* memory ``P is set on S and reset on R``: four conjuncts, sensors of S/R under ``next``;
* ``P is toggled on C``: four conjuncts, C read as a condition;
* ``stay there``: every region bit keeps its value.

Fixes over LTLMoP (§7 there): "at least once" and a bare "stay there" work; memories made by
"after each time" and "at least once" get an initial value.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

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
from fprimepy.logic.game import Part
from fprimepy.spec import ast
from fprimepy.spec.groups import Expansion, GroupTable, walk
from fprimepy.spec.regions import Regions

__all__ = ("Lowered", "SentenceLowering", "Vocabulary", "locative_key", "lower_sentences")

Kind = Literal["sensor", "robot"]
Prime = Callable[[Kind], bool]

_NOW: Prime = lambda kind: False  # noqa: E731
_NEXT: Prime = lambda kind: True  # noqa: E731
_MEMORY: Prime = lambda kind: kind == "sensor"  # noqa: E731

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

    @property
    def robot(self) -> tuple[str, ...]:
        return self.actions + self.customs


@dataclass(frozen=True)
class Lowered:
    """One conjunct produced by a sentence."""

    part: Part
    formula: Formula


@dataclass
class SentenceLowering:
    """Lowers sentences one by one; collects memory variables and warnings on the way."""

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
        known = [*v.sensors, *v.robot, *self.internal, *self.groups.names()]
        regions = list(v.regions.names) if v.regions is not None else []
        candidates = regions if region_context else known + regions
        close = difflib.get_close_matches(node.name, candidates, n=1) or difflib.get_close_matches(
            node.name, known + regions, n=1
        )
        hint = f"; did you mean {close[0]!r}?" if close else ""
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
        """The propositions of ``e`` in order, with whether each is a sensor or a robot one."""
        result: list[tuple[ast.Name | ast.Near | ast.Between, Kind]] = []
        for node in walk(e):
            if isinstance(node, ast.Near | ast.Between):
                result.append((node, "robot"))
            elif isinstance(node, ast.Name):
                kind = self.kind_of(node.name)
                if kind == "sensor":
                    result.append((node, "sensor"))
                elif kind in ("robot", "region"):
                    result.append((node, "robot"))
                elif kind == "group":
                    members = self.groups.groups[node.name]
                    for m in members:
                        result.extend(self._names(m))
            elif isinstance(node, ast.Quantified):
                for m in self.groups.groups.get(node.group, ()):
                    result.extend(self._names(m))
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
                    return go(arg, _NEXT)
                case ast.Quantified(quantifier, group):
                    members = self.groups.members(group, node.pos, self.file, self._source)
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
            return _NOW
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
            return _MEMORY
        return _NEXT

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
        now = self.expr(prop, _NOW)
        nxt = self.expr(prop, _NEXT)
        if kind == "start":
            return conj([Not(now), nxt])
        return conj([now, Not(nxt)])

    # ------------------------------------------------------------------ parts
    def _safety_part(self, body: ast.Expr) -> Part:
        names = self._names(body)
        sensors = [n for n, k in names if k == "sensor"]
        robots = [n for n, k in names if k == "robot"]
        if sensors and robots:
            second = sensors[0] if names[0][1] == "robot" else robots[0]

            def label(n: ast.Name | ast.Near | ast.Between) -> str:
                return n.name if isinstance(n, ast.Name) else locative_key(n)

            raise self._error(
                "a safety sentence may not mix sensor propositions "
                f"({', '.join(dict.fromkeys(label(n) for n in sensors))}) and robot propositions "
                f"({', '.join(dict.fromkeys(label(n) for n in robots))}); "
                "use a conditional ('if you are sensing ... then ...') instead",
                second.pos,
            )
        return "env_safety" if sensors else "sys_safety"

    def _liveness_part(self, body: ast.Expr) -> Part:
        names = self._names(body)
        return "env_liveness" if names and names[0][1] == "sensor" else "sys_liveness"

    def _stay(self, pos: ast.Pos) -> Formula:
        regions = self.vocabulary.regions
        if regions is None:
            raise self._error("'stay there' needs a map: this project has no regions", pos)
        return regions.stay()

    def _robot_goal(self, body: ast.Expr, pos: ast.Pos, what: str) -> None:
        if self._liveness_part(body) != "sys_liveness":
            raise self._error(f"'{what}' needs a robot goal, not a sensor", pos)

    def _fresh(self, base: str) -> str:
        taken = {*self.vocabulary.sensors, *self.vocabulary.robot, *self.internal}
        name, n = base, 1
        while name in taken:
            n += 1
            name = f"{base}_{n}"
        self.internal.append(name)
        return name

    def _label(self, e: ast.Expr) -> str:
        names = [n.name if isinstance(n, ast.Name) else locative_key(n) for n, _ in self._names(e)]
        clean = ["".join(ch if ch.isalnum() or ch == "_" else "_" for ch in n) for n in names]
        return "_".join(dict.fromkeys(clean)) or "true"

    # ------------------------------------------------------------------ requirements
    def _requirement(self, req: ast.Requirement, kind: str, cond: ast.Expr | None) -> list[Lowered]:
        """A requirement, alone (``cond`` None) or under a condition of the given kind."""

        def combine(c: Formula, r: Formula) -> Formula:
            if kind == "if":
                return Implies(c, r)
            if kind == "unless":
                return disj([r, c])
            return Iff(c, r)

        def no_iff(what: str) -> None:
            if kind == "iff":
                raise self._error(f"'if and only if' cannot be combined with '{what}'", req.pos)

        match req:
            case ast.Safety(body):
                part = self._safety_part(body)
                r = self.expr(body, _NEXT)
                if cond is None:
                    return [Lowered(part, r)]
                c = self.expr(cond, _NOW, env_safety=part == "env_safety")
                return [Lowered(part, combine(c, r))]
            case ast.Liveness(body):
                part = self._liveness_part(body)
                r = self.expr(body, _NOW, liveness=True)
                if cond is None:
                    return [Lowered(part, r)]
                c = self.expr(cond, _NOW, liveness=True)
                return [Lowered(part, combine(c, r))]
            case ast.Stay(pos):
                stay = self._stay(pos)
                if cond is None:
                    return [Lowered("sys_safety", stay)]
                no_iff("stay there")
                c = self.expr(cond, _NOW)
                return [Lowered("sys_safety", combine(c, stay))]
            case ast.GoAndStay(body, pos):
                no_iff("go to ... and stay there")
                self._robot_goal(body, pos, "go to ... and stay there")
                goal = self.expr(body, _NOW, liveness=True)
                hold = Implies(goal, self._stay(pos))
                if cond is None:
                    return [Lowered("sys_safety", hold), Lowered("sys_liveness", goal)]
                c = self.expr(cond, _NOW, liveness=True)
                return [
                    Lowered("sys_safety", combine(c, hold)),
                    Lowered("sys_liveness", combine(c, goal)),
                ]
            case ast.AtLeastOnce(body, pos):
                no_iff("at least once")
                self._robot_goal(body, pos, "at least once")
                m = self._fresh(f"m_once_{self._label(body)}")
                now = self.expr(body, _NOW)
                nxt = self.expr(body, _NEXT)
                result = [
                    Lowered("sys_init", Iff(Var(m), now)),
                    Lowered("sys_safety", Iff(Next(Var(m)), disj([Var(m), nxt]))),
                ]
                if cond is None:
                    return [*result, Lowered("sys_liveness", Var(m))]
                c = self.expr(cond, _NOW, liveness=True)
                return [*result, Lowered("sys_liveness", combine(c, Var(m)))]
        raise AssertionError(req)

    # ------------------------------------------------------------------ sentences
    def sentence(self, s: ast.Sentence, source: str) -> list[Lowered]:
        """The conjuncts of one (expanded) sentence."""
        self._source = source
        v = self.vocabulary
        match s:
            case ast.EnvInit(body):
                if isinstance(body, ast.BoolConst):
                    return (
                        [
                            Lowered(
                                "env_init",
                                conj(Var(x) if body.value else Not(Var(x)) for x in v.sensors),
                            )
                        ]
                        if v.sensors
                        else []
                    )
                self._only(body, "sensor", "an environment initial condition")
                return [Lowered("env_init", self.expr(body, _NOW))]
            case ast.SysInit(region, props):
                result: list[Lowered] = []
                if region is not None:
                    self._only(region, "region", "'starts in'")
                    result.append(Lowered("sys_init", self.expr(region, _NOW, region=True)))
                if props is not None:
                    if isinstance(props, ast.BoolConst):
                        result.append(
                            Lowered(
                                "sys_init",
                                conj(Var(x) if props.value else Not(Var(x)) for x in v.robot),
                            )
                        )
                    else:
                        self._only(props, "robot", "'starts with'")
                        result.append(Lowered("sys_init", self.expr(props, _NOW)))
                return result
            case ast.Plain(req):
                return self._requirement(req, "if", None)
            case ast.Conditional(kind, cond, req):
                return self._requirement(req, kind, cond)
            case ast.Memory(target, set_on, reset_on):
                p = self._target(target)
                st = self.expr(set_on, _MEMORY)
                rs = self.expr(reset_on, _MEMORY)
                P, nP = Var(p), Next(Var(p))
                return [
                    Lowered("sys_safety", Implies(conj([st, Not(rs)]), nP)),
                    Lowered("sys_safety", Implies(rs, Not(nP))),
                    Lowered("sys_safety", Implies(conj([P, Not(rs)]), nP)),
                    Lowered("sys_safety", Implies(conj([Not(P), Not(st)]), Not(nP))),
                ]
            case ast.Toggle(target, cond):
                p = self._target(target)
                c = self.expr(cond, _NOW)
                P, nP = Var(p), Next(Var(p))
                return [
                    Lowered("sys_safety", Implies(conj([P, c]), Not(nP))),
                    Lowered("sys_safety", Implies(conj([Not(P), c]), nP)),
                    Lowered("sys_safety", Implies(conj([P, Not(c)]), nP)),
                    Lowered("sys_safety", Implies(conj([Not(P), Not(c)]), Not(nP))),
                ]
            case ast.AfterEachTime(cond, goal):
                if not isinstance(goal, ast.Liveness):
                    raise self._error("'after each time' needs a goal such as 'visit r1'", goal.pos)
                self._robot_goal(goal.body, goal.pos, "after each time")
                m = self._fresh(f"m__{self._label(cond)}_without_{self._label(goal.body)}")
                c = self.expr(cond, _NOW)
                r_next = self.expr(goal.body, _NEXT)
                r_now = self.expr(goal.body, _NOW)
                M, nM = Var(m), Next(Var(m))
                return [
                    Lowered("sys_init", Not(M)),
                    Lowered("sys_safety", Iff(nM, conj([disj([c, M]), Not(r_next)]))),
                    Lowered("sys_safety", Implies(conj([Not(M), nM]), self._stay(goal.pos))),
                    Lowered("sys_liveness", Implies(M, r_now)),
                ]
            case ast.GroupDef() | ast.Correspondence():
                return []
        raise AssertionError(s)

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


def lower_sentences(
    expansions: Sequence[Expansion], lowering: SentenceLowering, sources: dict[int, str]
) -> list[tuple[Expansion, list[Lowered]]]:
    """Lower every expanded sentence, in order."""
    return [
        (x, lowering.sentence(x.sentence, sources.get(x.sentence.pos.line, ""))) for x in expansions
    ]
