"""Which part of a specification fails, in LTLMoP's terms (``GROneDebug``; ltlmop.md §4.3).

The system's side is examined when the game is unrealizable, in this order (the first that holds is
the cause): its initial condition is unsatisfiable; its transition relation admits no infinite run;
no infinite run starts in an initial state; a goal is unsatisfiable or can never recur along the
transition relation (even with a cooperating environment); the environment can pick initial
values that no allowed initial state matches (``standard`` semantics); the environment can force
a safety violation (the game without goals is unrealizable: deadlock); the environment can
prevent a goal (livelock). When the game is realizable, the environment's side is examined the same way: an
assumption that cannot hold, or that the system can make fail, makes the strategy vacuous.

Each cause comes with a predicate on sub-specifications, the oracle of the core search: the
sub-specification still fails in the same way.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

from fprimepy.synth.diagnosis.operators import (
    env_buchi_winning,
    env_safety_winning,
    exists_path,
    exists_path_visiting,
)
from fprimepy.synth.diagnosis.selection import Item, Selection
from fprimepy.synth.fixpoint import Semantics, solve_fixpoint
from fprimepy.synth.symbolic import SymbolicGame

__all__ = ("Agent", "Cause", "CauseName", "find_cause")

Agent = Literal["system", "environment"]
CauseName = Literal[
    "init_unsat",
    "trans_unsat",
    "init_trans",
    "goal_unsat",
    "goal_trans",
    "init_unrealizable",
    "deadlock",
    "livelock",
    "realizable",
]
Predicate = Callable[[Selection, Sequence[Item]], bool]


@dataclass(frozen=True)
class Cause:
    """A failure: who fails, how, the goals concerned, and the items the core search may delete
    (``candidates``) or must keep (``context``)."""

    agent: Agent | None
    name: CauseName
    goals: tuple[Item, ...] = ()
    candidates: tuple[Item, ...] = ()
    context: tuple[Item, ...] = ()
    semantics: Semantics = "standard"

    def still_fails(self, sel: Selection, keep: Sequence[Item]) -> bool:
        """Whether the sub-specification ``keep + context`` fails in the same way."""
        chosen = (*keep, *self.context)
        if self.agent == "system" and self.name in ("deadlock", "livelock"):
            return _unrealizable(sel, chosen, self.semantics)
        return _PREDICATES[(self.agent, self.name)](sel, chosen)


def _is_false(g: SymbolicGame, u: object) -> bool:
    return bool(u == g.bdd.false)


def _goals(items: Sequence[Item], part: str) -> list[Item]:
    return [i for i in items if i.part == part]


# -- system side (both players cooperate for satisfiability) ------------------------------------


def _sys_init_unsat(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return _is_false(g, g.sys_init)


def _sys_trans_unsat(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return _is_false(g, exists_path(g, g.env_trans & g.sys_trans))


def _sys_init_trans(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return _is_false(g, g.env_init & g.sys_init & exists_path(g, g.env_trans & g.sys_trans))


def _sys_goal_unsat(sel: Selection, keep: Sequence[Item]) -> bool:
    goals = _goals(keep, "sys_liveness")
    return bool(goals) and all(_is_false(sel.full, i.node) for i in goals)


def _sys_goal_trans(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    goals = [i.node for i in _goals(keep, "sys_liveness")]
    if not goals:
        return False
    runs = exists_path_visiting(g, g.env_trans & g.sys_trans, goals)
    return _is_false(g, g.env_init & g.sys_init & runs)


def _sys_init_unrealizable(sel: Selection, keep: Sequence[Item]) -> bool:
    """Standard semantics: some admissible initial input has no allowed initial state."""
    g = sel.symbolic(keep)
    bdd = g.bdd
    admissible = bdd.exist(g.sys_vars, g.env_init)
    return not _is_false(g, admissible & ~bdd.exist(g.sys_vars, g.env_init & g.sys_init))


def _unrealizable(sel: Selection, keep: Sequence[Item], semantics: Semantics) -> bool:
    g = sel.symbolic(keep)
    return not solve_fixpoint(g, semantics=semantics).realizable


# -- environment side (the system's safety limits the system's moves) ----------------------------


def _env_init_unsat(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return _is_false(g, g.env_init)


def _env_trans_unsat(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return _is_false(g, exists_path(g, g.env_trans))


def _env_init_trans(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return _is_false(g, g.env_init & exists_path(g, g.env_trans))


def _env_goal_unsat(sel: Selection, keep: Sequence[Item]) -> bool:
    goals = _goals(keep, "env_liveness")
    return bool(goals) and all(_is_false(sel.full, i.node) for i in goals)


def _env_goal_trans(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    goals = [i.node for i in _goals(keep, "env_liveness")]
    if not goals:
        return False
    return _is_false(g, g.env_init & exists_path_visiting(g, g.env_trans, goals))


def _env_deadlock(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    return not _is_false(g, g.env_init & g.sys_init & ~env_safety_winning(g))


def _env_livelock(sel: Selection, keep: Sequence[Item]) -> bool:
    g = sel.symbolic(keep)
    goals = [i.node for i in _goals(keep, "env_liveness")]
    if not goals:
        return False
    return not _is_false(g, g.env_init & g.sys_init & ~env_buchi_winning(g, goals))


_PREDICATES: dict[tuple[Agent | None, CauseName], Predicate] = {
    ("system", "init_unsat"): _sys_init_unsat,
    ("system", "trans_unsat"): _sys_trans_unsat,
    ("system", "init_trans"): _sys_init_trans,
    ("system", "goal_unsat"): _sys_goal_unsat,
    ("system", "goal_trans"): _sys_goal_trans,
    ("system", "init_unrealizable"): _sys_init_unrealizable,
    ("environment", "init_unsat"): _env_init_unsat,
    ("environment", "trans_unsat"): _env_trans_unsat,
    ("environment", "init_trans"): _env_init_trans,
    ("environment", "goal_unsat"): _env_goal_unsat,
    ("environment", "goal_trans"): _env_goal_trans,
    ("environment", "deadlock"): _env_deadlock,
    ("environment", "livelock"): _env_livelock,
}


def _system_cause(sel: Selection, semantics: Semantics) -> Cause:
    items = sel.items
    inits = [i for i in items if i.part in ("env_init", "sys_init")]
    safety = [i for i in items if i.part in ("env_safety", "sys_safety")]
    env = [i for i in items if i.part.startswith("env")]
    goals = list(sel.of("sys_liveness"))
    own = [*sel.of("sys_init"), *sel.of("sys_safety")]

    def cause(
        name: CauseName, gs: Sequence[Item], cands: Sequence[Item], ctx: Sequence[Item] = ()
    ) -> Cause:
        return Cause("system", name, tuple(gs), tuple(cands), tuple(ctx), semantics)

    checks: list[Cause] = [
        cause("init_unsat", (), sel.of("sys_init")),
        cause("trans_unsat", (), safety),
        cause("init_trans", (), [*inits, *safety]),
    ]
    for c in checks:
        if c.still_fails(sel, c.candidates):
            return c
    unsat = [g for g in goals if _sys_goal_unsat(sel, [g])]
    if unsat:
        return cause("goal_unsat", unsat, unsat)
    for group in [[g] for g in goals] + ([goals] if len(goals) > 1 else []):
        c = cause("goal_trans", group, [*inits, *safety, *group])
        if c.still_fails(sel, c.candidates):
            return c
    if semantics == "standard":
        start = cause("init_unrealizable", (), sel.of("sys_init"), env)
        if start.still_fails(sel, start.candidates):
            return start
    deadlock = cause("deadlock", (), own, env)
    if deadlock.still_fails(sel, deadlock.candidates):
        return deadlock
    for g in goals:
        c = cause("livelock", [g], [*own, g], env)
        if c.still_fails(sel, c.candidates):
            return c
    return cause("livelock", goals, [*own, *goals], env)


def _environment_cause(sel: Selection) -> Cause | None:
    items = sel.items
    own_init = list(sel.of("env_init"))
    own_safety = list(sel.of("env_safety"))
    goals = list(sel.of("env_liveness"))
    sys = [i for i in items if i.part.startswith("sys")]

    def cause(
        name: CauseName, gs: Sequence[Item], cands: Sequence[Item], ctx: Sequence[Item] = ()
    ) -> Cause:
        return Cause("environment", name, tuple(gs), tuple(cands), tuple(ctx))

    checks: list[Cause] = [
        cause("init_unsat", (), own_init),
        cause("trans_unsat", (), own_safety),
        cause("init_trans", (), [*own_init, *own_safety]),
    ]
    for c in checks:
        if c.still_fails(sel, c.candidates):
            return c
    unsat = [g for g in goals if _env_goal_unsat(sel, [g])]
    if unsat:
        return cause("goal_unsat", unsat, unsat)
    for group in [[g] for g in goals] + ([goals] if len(goals) > 1 else []):
        c = cause("goal_trans", group, [*own_init, *own_safety, *group])
        if c.still_fails(sel, c.candidates):
            return c
    deadlock = cause("deadlock", (), [*own_init, *own_safety], sys)
    if deadlock.still_fails(sel, deadlock.candidates):
        return deadlock
    for group in [[g] for g in goals] + ([goals] if len(goals) > 1 else []):
        c = cause("livelock", group, [*own_init, *own_safety, *group], sys)
        if c.still_fails(sel, c.candidates):
            return c
    return None


def find_cause(sel: Selection, semantics: Semantics) -> Cause:
    """The first cause of failure of the whole specification (``realizable`` when none)."""
    full = sel.symbolic(sel.items)
    if not solve_fixpoint(full, semantics=semantics).realizable:
        return _system_cause(sel, semantics)
    env = _environment_cause(sel)
    return env if env is not None else Cause(None, "realizable")
