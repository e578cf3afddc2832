"""GR(1) synthesis on BDDs: realizability, winning sets and goal-counter strategies.

``solve(game)`` decides a :class:`~fprimepy.logic.GR1Game` with the three-nested fixpoint of Bloem,
Jobstmann, Piterman, Pnueli and Sa'ar (JCSS 2012) on ``dd.cudd`` (or ``dd.autoref``) and returns a
:class:`Solution`; ``Solution.strategy()`` is the explicit strategy automaton. The operators
(``cpre``, ``attractor``, ``winning_set``, ...) are in :mod:`fprimepy.synth.fixpoint`.
"""

from fprimepy.formats.infix import parse_infix
from fprimepy.formats.json_game import parse_game_json, read_game_json
from fprimepy.formats.slugsin import parse_slugsin, read_slugsin
from fprimepy.synth.backend import BACKENDS, Backend, open_backend
from fprimepy.synth.controller import build_controller
from fprimepy.synth.explicit import enumerate_automaton
from fprimepy.synth.fixpoint import (
    GoalLayers,
    Semantics,
    WinningRegion,
    attractor,
    cpre,
    cpre_state,
    initial_ok,
    losing_initial_states,
    solve_fixpoint,
    winning_set,
)
from fprimepy.synth.solver import SEMANTICS, Solution, SolveStats, Unrealizable, solve
from fprimepy.synth.strategy import SymbolicStrategy, build_strategy
from fprimepy.synth.symbolic import SymbolicGame, build_symbolic, prime_name

__all__ = (
    "BACKENDS",
    "SEMANTICS",
    "Backend",
    "GoalLayers",
    "Semantics",
    "Solution",
    "SolveStats",
    "SymbolicGame",
    "SymbolicStrategy",
    "Unrealizable",
    "WinningRegion",
    "attractor",
    "build_controller",
    "build_strategy",
    "build_symbolic",
    "cpre",
    "cpre_state",
    "enumerate_automaton",
    "initial_ok",
    "losing_initial_states",
    "open_backend",
    "parse_game_json",
    "parse_infix",
    "parse_slugsin",
    "prime_name",
    "read_game_json",
    "read_slugsin",
    "solve",
    "solve_fixpoint",
    "winning_set",
)
