"""Why a specification has no strategy, in the user's words (LTLMoP's analysis, cores and Mopsy).

``diagnose(game)`` names the failing part (unsatisfiable or unrealizable; initial condition,
safety, or a goal; the system's or the environment's side) and a smallest set of the user's
sentences that still fails; ``counterstrategy(game)`` is the environment's winning strategy as an
automaton (ranks ``(i,j)``); ``explain(game)`` replays it against the user, who plays the robot.
"""

from fprimepy.synth.diagnosis.analysis import Agent, CauseName
from fprimepy.synth.diagnosis.counterstrategy import (
    Counterstrategy,
    Memory,
    compute_counterstrategy,
)
from fprimepy.synth.diagnosis.diagnose import counterstrategy, diagnose
from fprimepy.synth.diagnosis.replay import EXIT_NO_STRATEGY, explain
from fprimepy.synth.diagnosis.report import Diagnosis, DiagnosisKind, Part

__all__ = (
    "EXIT_NO_STRATEGY",
    "Agent",
    "CauseName",
    "Counterstrategy",
    "Diagnosis",
    "DiagnosisKind",
    "Memory",
    "Part",
    "compute_counterstrategy",
    "counterstrategy",
    "diagnose",
    "explain",
)
