"""Fixpoints that explain a failing GR(1) specification, as short named operators.

Notation as in :mod:`fprimepy.synth.fixpoint`: ``x``/``y`` the environment's/system's variables,
primed = next values, ``rho`` a transition relation over ``x, y, x', y'``, goals ``J`` transition
formulas. Satisfiability asks whether *some* run exists (both players cooperate); realizability
whether one player can force it (Bloem et al., "Synthesis of Reactive(1) Designs", JCSS 2012;
Könighofer, Hofferek, Bloem, "Debugging formal specifications: a practical approach using
model-based diagnosis and counterstrategies", STTT 15(5) 2013, for the environment's side and the
counterstrategy).
"""

from __future__ import annotations

from collections.abc import Sequence

from fprimepy.synth.backend import Node
from fprimepy.synth.symbolic import SymbolicGame

__all__ = (
    "env_buchi_winning",
    "env_cox",
    "env_safety_winning",
    "exists_path",
    "exists_path_visiting",
    "pre_exists",
)


def pre_exists(g: SymbolicGame, rho: Node, target: Node) -> Node:
    """``EX(T) = \\E x', y' . rho & T``: some joint move along ``rho`` satisfies ``T``."""
    return g.bdd.exist(g.primed, rho & target)


def exists_path(g: SymbolicGame, rho: Node) -> Node:
    """``nu Z . EX(rho & Z')``: the states where some infinite run along ``rho`` starts."""
    z = g.bdd.true
    while True:
        new = pre_exists(g, rho, g.prime(z))
        if new == z:
            return z
        z = new


def exists_path_visiting(g: SymbolicGame, rho: Node, goals: Sequence[Node]) -> Node:
    """``nu Z . /\\_j mu Y . EX(rho & ((J_j & Z') | Y'))``: the states where some infinite run
    along ``rho`` satisfies every ``J_j`` infinitely often (cooperative generalized Büchi)."""
    bdd = g.bdd
    z = bdd.true
    while True:
        new_z = z
        for goal in goals:
            y = bdd.false
            while True:
                new_y = pre_exists(g, rho, (goal & g.prime(z)) | g.prime(y))
                if new_y == y:
                    break
                y = new_y
            new_z = new_z & y
        if new_z == z:
            return z
        z = new_z


def env_cox(g: SymbolicGame, target: Node) -> Node:
    """``cox_env(T) = \\E x' . env_trans & \\A y' . (sys_trans -> T)``: the environment has a move
    such that every system answer allowed by the system's safety lands in ``T``. It is the dual of
    ``cpre``: ``cpre(T) = !cox_env(!T)``."""
    be = g.backend
    answers = be.or_forall(~g.sys_trans, target, g.sys_primed)
    return g.bdd.exist(g.env_primed, g.env_trans & answers)


def env_safety_winning(g: SymbolicGame) -> Node:
    """``nu Z . cox_env(Z')``: the states from which the environment can keep its safety forever,
    however the system moves (within the system's safety)."""
    z = g.bdd.true
    while True:
        new = env_cox(g, g.prime(z))
        if new == z:
            return z
        z = new


def env_buchi_winning(g: SymbolicGame, goals: Sequence[Node]) -> Node:
    """``nu Z . /\\_i mu Y . cox_env((J^e_i & Z') | Y')``: the states from which the environment can
    keep its safety and reach every one of its goals infinitely often, however the system moves."""
    bdd = g.bdd
    z = bdd.true
    while True:
        new_z = z
        for goal in goals:
            y = bdd.false
            while True:
                new_y = env_cox(g, (goal & g.prime(z)) | g.prime(y))
                if new_y == y:
                    break
                y = new_y
            new_z = new_z & y
        if new_z == z:
            return z
        z = new_z
