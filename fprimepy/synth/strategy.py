"""Strategy extraction: a memoryful strategy with one goal counter (JTLV / slugs style).

From the layers of the last fixpoint round (Bloem et al. 2012, Sec. 5), goal ``j``'s positional
strategy is built as slugs does: scanning the layers ``(r, i)`` in order, every (state, env move)
takes the moves of the *first* entry that covers it, so the robot always makes progress:

* rho1: in layer ``r = 0`` the move reaches ``J^s_j`` inside the winning set; then the counter
  switches to the next goal (skipping over goals the same move also satisfies);
* rho2: in layer ``r > 0`` the move descends to ``Y[j][r-1]``, a lower basin layer;
* rho3: otherwise the move stays in ``X[j][r][i]`` while the environment violates ``J^e_i``.

:class:`SymbolicStrategy` keeps, per goal, the ordered list of cases ``(when, target)``: in the
(state, env move) pairs ``when`` the system moves into ``target`` (slugs's ``strategyDumpingData``).
The per-goal relations ``moves[j](x, y, x', y')`` are built from them only on demand (for the
symbolic controller): they are much larger than the cases (AMBA 3: ~100k nodes per goal, and
most of the extraction time). :func:`fprimepy.synth.explicit.enumerate_automaton` turns the
cases into an explicit :class:`~fprimepy.logic.Automaton`,
:func:`fprimepy.synth.controller.build_controller` into a symbolic one.
"""

from __future__ import annotations

from dataclasses import dataclass

from fprimepy.synth.backend import Node
from fprimepy.synth.fixpoint import WinningRegion
from fprimepy.synth.symbolic import SymbolicGame

__all__ = ("Case", "SymbolicStrategy", "build_strategy")


@dataclass(frozen=True)
class Case:
    """In the (state, env move) pairs ``when`` (over ``x, y, x'``), move into ``target``."""

    when: Node
    target: Node


@dataclass
class SymbolicStrategy:
    """Goal ``j``'s cases ``cases[j]`` (first match wins) and the winning set ``z``."""

    game: SymbolicGame
    z: Node
    cases: list[list[Case]]
    _moves: list[Node] | None = None

    @property
    def moves(self) -> list[Node]:
        """Goal ``j``'s move relation over ``x, y, x', y'``: ``\\/_k when_k & target_k``, within
        both players' safety (built on first use)."""
        if self._moves is None:
            g = self.game
            bdd = g.bdd
            self._moves = []
            for cases in self.cases:
                relation = bdd.false
                for case in cases:
                    relation = relation | (case.when & case.target & g.sys_trans)
                self._moves.append(relation & g.env_trans)
        return self._moves


def build_strategy(g: SymbolicGame, region: WinningRegion) -> SymbolicStrategy:
    """Goal-by-goal positional strategies from the stored layers (slugs's extraction order).

    For layer ``(r, i)`` with target ``T = (J^s_j & Z') | Y[r-1]' | (!J^e_i & X[r][i]')``, the
    (state, env move) pairs not covered yet from which ``X[r][i]`` can move into ``T`` (one
    relational product ``\\E y' . sys_trans & T``) become the case ``(when, T)``.
    """
    bdd = g.bdd
    be = g.backend
    z_next = g.prime(region.z)
    not_assumptions = [~a for a in g.env_goals]
    per_goal: list[list[Case]] = []
    for goal, layers in zip(g.sys_goals, region.layers, strict=True):
        reach_goal = goal & z_next
        covered = bdd.false
        below = bdd.false
        cases: list[Case] = []
        for y, xs in zip(layers.y, layers.x, strict=True):
            live = reach_goal | g.prime(below)
            for x, not_a in zip(xs, not_assumptions, strict=True):
                target = live | (not_a & g.prime(x))
                when = x & be.and_exists(g.sys_trans, target, g.sys_primed) & ~covered
                if when != bdd.false:
                    cases.append(Case(when, target))
                    covered = covered | when
            below = y
        per_goal.append(cases)
    return SymbolicStrategy(g, region.z, per_goal)
