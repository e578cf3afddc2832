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

from dataclasses import dataclass

from fprimepy.logic.formula import Formula, Iff, Implies, Next, Not, Var, conj, disj
from fprimepy.logic.game import Part
from fprimepy.spec import ast
from fprimepy.spec.expressions import (
    MEMORY,
    NEXT,
    NOW,
    ExpressionLowering,
    Vocabulary,
    locative_key,
)

__all__ = ("Lowered", "SentenceLowering", "Vocabulary", "locative_key")


@dataclass(frozen=True)
class Lowered:
    """One conjunct produced by a sentence."""

    part: Part
    formula: Formula


@dataclass
class SentenceLowering(ExpressionLowering):
    """Lowers sentences one by one; collects memory variables and warnings on the way."""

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

    def _liveness_part(self, body: ast.Expr, warn: bool = False) -> Part:
        """LTLMoP's rule: the first proposition decides whose goal a liveness is."""
        names = self._names(body)
        part: Part = "env_liveness" if names and names[0][1] == "sensor" else "sys_liveness"
        if warn and len({kind for _, kind in names}) > 1:
            first = names[0][0]
            label = first.name if isinstance(first, ast.Name) else locative_key(first)
            whose = "an environment" if part == "env_liveness" else "a robot"
            self._warn(
                f"this goal mixes sensor and robot propositions; it is {whose} goal because "
                f"{label!r} comes first (as in LTLMoP)",
                first.pos,
            )
        return part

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
                r = self.expr(body, NEXT)
                if cond is None:
                    return [Lowered(part, r)]
                c = self.expr(cond, NOW, env_safety=part == "env_safety")
                return [Lowered(part, combine(c, r))]
            case ast.Liveness(body):
                part = self._liveness_part(body, warn=True)
                r = self.expr(body, NOW, liveness=True)
                if cond is None:
                    return [Lowered(part, r)]
                c = self.expr(cond, NOW, liveness=True)
                return [Lowered(part, combine(c, r))]
            case ast.Stay(pos):
                stay = self._stay(pos)
                if cond is None:
                    return [Lowered("sys_safety", stay)]
                no_iff("stay there")
                c = self.expr(cond, NOW)
                return [Lowered("sys_safety", combine(c, stay))]
            case ast.GoAndStay(body, pos):
                no_iff("go to ... and stay there")
                self._robot_goal(body, pos, "go to ... and stay there")
                goal = self.expr(body, NOW, liveness=True)
                hold = Implies(goal, self._stay(pos))
                if cond is None:
                    return [Lowered("sys_safety", hold), Lowered("sys_liveness", goal)]
                c = self.expr(cond, NOW, liveness=True)
                return [
                    Lowered("sys_safety", combine(c, hold)),
                    Lowered("sys_liveness", combine(c, goal)),
                ]
            case ast.AtLeastOnce(body, pos):
                no_iff("at least once")
                self._robot_goal(body, pos, "at least once")
                m = self._fresh(f"m_once_{self._label(body)}")
                now = self.expr(body, NOW)
                nxt = self.expr(body, NEXT)
                result = [
                    Lowered("sys_init", Iff(Var(m), now)),
                    Lowered("sys_safety", Iff(Next(Var(m)), disj([Var(m), nxt]))),
                ]
                if cond is None:
                    return [*result, Lowered("sys_liveness", Var(m))]
                c = self.expr(cond, NOW, liveness=True)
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
                return [Lowered("env_init", self.expr(body, NOW))]
            case ast.SysInit(region, props):
                result: list[Lowered] = []
                if region is not None:
                    self._only(region, "region", "'starts in'")
                    result.append(Lowered("sys_init", self.expr(region, NOW, region=True)))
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
                        result.append(Lowered("sys_init", self.expr(props, NOW)))
                return result
            case ast.Plain(req):
                return self._requirement(req, "if", None)
            case ast.Conditional(kind, cond, req):
                return self._requirement(req, kind, cond)
            case ast.Memory(target, set_on, reset_on):
                p = self._target(target)
                st = self.expr(set_on, MEMORY)
                rs = self.expr(reset_on, MEMORY)
                P, nP = Var(p), Next(Var(p))
                return [
                    Lowered("sys_safety", Implies(conj([st, Not(rs)]), nP)),
                    Lowered("sys_safety", Implies(rs, Not(nP))),
                    Lowered("sys_safety", Implies(conj([P, Not(rs)]), nP)),
                    Lowered("sys_safety", Implies(conj([Not(P), Not(st)]), Not(nP))),
                ]
            case ast.Toggle(target, cond):
                p = self._target(target)
                c = self.expr(cond, NOW)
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
                c = self.expr(cond, NOW)
                r_next = self.expr(goal.body, NEXT)
                r_now = self.expr(goal.body, NOW)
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
