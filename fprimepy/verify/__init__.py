"""An independent verifier of strategy automata against GR(1) games.

It shares no code with the solver (:mod:`fprimepy.synth`): formulas are evaluated on explicit states
by its own evaluator and the liveness check finds strongly connected components with its own
iterative Tarjan (:mod:`fprimepy.verify.graphs`). A
strategy the solver extracted is thus checked by a second, simpler implementation.
"""

from fprimepy.verify.checks import DEFAULT_LIMIT, Semantics, verify
from fprimepy.verify.report import Problem, ProblemKind, VerificationReport

__all__ = ("DEFAULT_LIMIT", "Problem", "ProblemKind", "Semantics", "VerificationReport", "verify")
