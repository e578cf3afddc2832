"""An independent verifier of strategy automata against GR(1) games.

It shares no code with the solver (:mod:`fprimepy.synth`): formulas are evaluated on explicit states
by its own evaluator and the liveness check finds strongly connected components with its own
iterative Tarjan (:mod:`fprimepy.verify.graphs`). A
strategy the solver extracted is thus checked by a second, simpler implementation. A symbolic
strategy is checked on BDDs (:mod:`fprimepy.verify.symbolic`), the game's formulas translated by
the verifier's own builder.
"""

from fprimepy.verify.checks import DEFAULT_LIMIT, Semantics, verify
from fprimepy.verify.report import Problem, ProblemKind, VerificationReport
from fprimepy.verify.symbolic import verify_symbolic

__all__ = (
    "DEFAULT_LIMIT",
    "Problem",
    "ProblemKind",
    "Semantics",
    "VerificationReport",
    "verify",
    "verify_symbolic",
)
