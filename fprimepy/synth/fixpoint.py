"""The GR(1) fixpoints on BDDs, as short operators that read like the paper.

Bloem, Jobstmann, Piterman, Pnueli, Sa'ar, "Synthesis of Reactive(1) Designs", JCSS 78(3) 2012,
Sec. 3 (thesis formula 2-2). With ``x`` the environment's and ``y`` the system's variables:

    cpre(T)  = \\A x' . env_trans -> \\E y' . sys_trans & T          (T over x, y, x', y')
    W        = nu Z. /\\_j mu Y. \\/_i nu X. cpre( (J^s_j & Z') | Y' | (!J^e_i & X') )

The goals ``J^s_j`` and assumptions ``J^e_i`` are transition formulas (slugs's transition-based
GR(1); how a state formula ``J`` is read, on the state left or the one entered, is
:class:`~fprimepy.synth.symbolic.SymbolicGame`'s choice).

Implementation choices (each measured on the corpus, see ``tools/bench/synth.py``):

* Gauss-Seidel outer iteration (JTLV, slugs, omega): after goal ``j``, ``Z := Z & Y_j``; the
  goals are taken cyclically and the fixpoint ends once ``n`` consecutive goals left ``Z``
  unchanged (not at the end of a full round: that saves up to a round). Sound: ``Z`` stays above
  the greatest fixpoint and ends as a post-fixpoint of the paper's operator.
* Fixpoint recycling (slugs's ``--fixedPointRecycling``): the inner ``nu X`` for (goal j, Y step r,
  assumption i) starts from its value in the previous round instead of TRUE. Sound because ``Z``
  only shrinks, so every ``X[j][r][i]`` only shrinks; the iteration ``X := X & cpre(..X..)`` from
  any start above the greatest fixpoint reaches exactly it.
* ``nu X`` inside ``Z``: every ``X`` iteration starts from ``Z`` (and the recycled value), i.e.
  computes ``nu X. Z & cpre(...)``. Sound: at the fixpoint every state of an ``X`` is winning
  (from it the system reaches ``J^s_j & Z`` or waits in ``!J^e_i`` forever), so the restriction
  changes nothing there, and the restricted operator is still monotone on the way down.
* Early exit (unrealizable): ``Z`` only shrinks, so once the initial condition fails for the
  current ``Z`` it fails for the final one.

Measured (work counts, ``X`` steps): recycling 437 -> 310 on AMBA 2, 768 -> 644 on GenBuf 20;
``nu X`` inside ``Z`` then 288 -> 207 and 644 -> 414; CUDD sifting is indispensable (AMBA 2
0.33 s with it, 5.8 s without; GenBuf 5 0.035 s vs 23.6 s), keeping ``x, x'`` grouped during
sifting saves another 1.3-1.8x on GenBuf/AMBA.
* ``cpre`` is one relational product ``\\E y'`` (CUDD ``Cudd_bddAndAbstract``) and one
  ``\\A x'`` fused with the implication (``or_forall``), each quantifying a player's primed
  variables in one call.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TypeAlias

from fprimepy.logic.types import Semantics
from fprimepy.synth.backend import Node
from fprimepy.synth.symbolic import SymbolicGame

__all__ = (
    "FixpointStats",
    "GoalLayers",
    "Semantics",
    "WinningRegion",
    "attractor",
    "cpre",
    "cpre_state",
    "initial_ok",
    "losing_initial_states",
    "solve_fixpoint",
    "winning_set",
)


ProgressHook: TypeAlias = Callable[[str, int, int, int, int], None]
"""Called as ``hook(phase, round, goal, y_step, z_nodes)`` while the fixpoint runs."""


def cpre(g: SymbolicGame, target: Node) -> Node:
    """The controllable predecessor of the transition set ``target``.

    ``cpre(T) = \\A x' . env_trans -> \\E y' . (sys_trans & T)``: for every environment move the
    system has a move into ``T`` (quantifiers: env's next values first, universally; then the
    system's, existentially: the system sees ``x'`` before choosing ``y'``).
    """
    be = g.backend
    sys_moves = be.and_exists(g.sys_trans, target, g.sys_primed)
    return be.or_forall(~g.env_trans, sys_moves, g.env_primed)


def cpre_state(g: SymbolicGame, states: Node) -> Node:
    """``cpre(states')``: where the system can force the next state into ``states``."""
    return cpre(g, g.prime(states))


def attractor(g: SymbolicGame, target: Node) -> Node:
    """``mu Y. target | cpre(Y')``: the states where the system can force a visit to ``target``."""
    y = g.bdd.false
    while True:
        new = target | cpre_state(g, y)
        if new == y:
            return y
        y = new


def initial_ok(g: SymbolicGame, z: Node, semantics: Semantics = "standard") -> bool:
    """Whether the initial condition holds for the winning set ``z``.

    ``standard`` (slugs's default, the corpus's semantics): ``\\A x . env_init -> \\E y .
    sys_init & z`` (when ``env_init`` mentions ``y``, the environment's admissible inputs are
    ``\\E y . env_init``). ``robotics`` (LTLMoP with slugs):
    ``\\A x, y . env_init & sys_init -> z``.
    """
    return bool(losing_initial_states(g, z, semantics) == g.bdd.false)


def losing_initial_states(g: SymbolicGame, z: Node, semantics: Semantics = "standard") -> Node:
    """The initial inputs (``standard``) or states (``robotics``) that ``z`` does not win."""
    bdd = g.bdd
    if semantics == "robotics":
        return g.env_init & g.sys_init & ~z
    admissible = bdd.exist(g.sys_vars, g.env_init)
    winnable = bdd.exist(g.sys_vars, g.env_init & g.sys_init & z)
    return admissible & ~winnable


@dataclass
class GoalLayers:
    """What the last round of the fixpoint computed for one system goal ``j``.

    ``y[r]`` is the ``(r+1)``-th iterate of ``mu Y`` (increasing; ``y[-1]`` is ``Y_j``, which
    equals the winning set at the fixpoint). ``x[r][i]`` is ``nu X`` for assumption ``i`` with
    ``Y = y[r-1]`` (``Y = FALSE`` for ``r = 0``); ``y[r] = \\/_i x[r][i]``: the paper's
    ``mY[j][r]`` and ``mX[j][r][i]``.
    """

    y: list[Node] = field(default_factory=list)
    x: list[list[Node]] = field(default_factory=list)


@dataclass
class FixpointStats:
    rounds: int = 0
    y_steps: int = 0
    x_steps: int = 0
    cpre_calls: int = 0
    seconds: float = 0.0
    early_exit: bool = False


@dataclass
class WinningRegion:
    """The result of :func:`solve_fixpoint`.

    ``z`` is the winning set, or (after an early exit, ``exact`` False) a superset of it that
    already fails the initial condition. ``layers[j]`` are goal ``j``'s layers (complete when
    ``exact``).
    """

    z: Node
    layers: list[GoalLayers]
    realizable: bool
    exact: bool
    stats: FixpointStats


def _nu_x(
    g: SymbolicGame,
    live: Node,
    not_assumption: Node,
    start: Node | None,
    stats: FixpointStats,
) -> Node:
    """``nu X. cpre(live | (!J^e_i & X'))`` below ``start`` (or from TRUE).

    From a ``start`` above the greatest fixpoint, ``X := X & cpre(..X..)`` decreases to it.
    """
    bdd = g.bdd
    if not_assumption == bdd.false:
        stats.cpre_calls += 1
        stats.x_steps += 1
        reached = cpre(g, live)
        return reached if start is None else reached & start
    x = bdd.true if start is None else start
    while True:
        stats.cpre_calls += 1
        stats.x_steps += 1
        new = cpre(g, live | (not_assumption & g.prime(x)))
        if start is not None:
            new = new & x
        if new == x:
            return x
        x = new


def _mu_y(
    g: SymbolicGame,
    z: Node,
    goal: Node,
    not_assumptions: Sequence[Node],
    previous: GoalLayers | None,
    stats: FixpointStats,
    *,
    inside_z: bool,
) -> GoalLayers:
    """``mu Y. \\/_i nu X. cpre((J^s_j & Z') | Y' | (!J^e_i & X'))`` with its layers.

    ``inside_z``: compute every ``nu X`` below ``Z`` (sound: at the fixpoint every X state is
    winning, so the restriction changes nothing there, and it is monotone in ``Z`` on the way).
    """
    bdd = g.bdd
    reach_goal = goal & g.prime(z)
    layers = GoalLayers()
    y = bdd.false
    r = 0
    while True:
        stats.y_steps += 1
        live = reach_goal | g.prime(y)
        new_y = y
        xs: list[Node] = []
        for i, not_a in enumerate(not_assumptions):
            start = z if inside_z else None
            if previous is not None and previous.y:
                recycled = previous.x[r][i] if r < len(previous.x) else previous.y[-1]
                start = recycled if start is None else recycled & start
            x = _nu_x(g, live, not_a, start, stats)
            xs.append(x)
            new_y = new_y | x
        if new_y == y:
            return layers
        y = new_y
        layers.y.append(y)
        layers.x.append(xs)
        r += 1


def solve_fixpoint(
    g: SymbolicGame,
    *,
    semantics: Semantics = "standard",
    early_exit: bool = True,
    recycle: bool = True,
    inside_z: bool = True,
    progress: ProgressHook | None = None,
) -> WinningRegion:
    """The winning set ``nu Z. /\\_j mu Y. \\/_i nu X. cpre(...)`` with every goal's layers."""
    start_time = time.perf_counter()
    stats = FixpointStats()
    bdd = g.bdd
    not_assumptions = [~a for a in g.env_goals]
    z = bdd.true
    n_goals = len(g.sys_goals)
    layers: list[GoalLayers] = [GoalLayers() for _ in g.sys_goals]
    # cyclic Gauss-Seidel: stop once n consecutive goals left Z unchanged; each goal's layers
    # were then computed with the final Z, and no goal is recomputed needlessly
    stable = 0
    step = 0
    while stable < n_goals:
        j = step % n_goals
        stats.rounds = step // n_goals + 1
        step += 1
        previous = layers[j] if recycle and layers[j].y else None
        layers[j] = _mu_y(g, z, g.sys_goals[j], not_assumptions, previous, stats, inside_z=inside_z)
        y_j = layers[j].y[-1] if layers[j].y else bdd.false
        new_z = z & y_j
        if progress is not None:
            progress("fixpoint", stats.rounds, j, len(layers[j].y), new_z.dag_size)
        if new_z == z:
            stable += 1
            continue
        z = new_z
        stable = 0
        if early_exit and not initial_ok(g, z, semantics):
            stats.early_exit = True
            stats.seconds = time.perf_counter() - start_time
            return WinningRegion(z, layers, False, False, stats)
    stats.seconds = time.perf_counter() - start_time
    return WinningRegion(z, layers, initial_ok(g, z, semantics), True, stats)


def winning_set(g: SymbolicGame) -> Node:
    """The exact winning set: every state from which the system wins, whatever the initial one."""
    return solve_fixpoint(g, early_exit=False).z
