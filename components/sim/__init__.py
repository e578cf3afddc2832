"""Components of the built-in simulator: Start, Move, the actions and the robots' stepping."""

from fprimepy.components.sim.actions import (
    BEHAVIOURS,
    Behaviour,
    SimInterruptibleAction,
    SimSyncAction,
    SimUninterruptibleAction,
    make_behaviour,
)
from fprimepy.components.sim.motion import SimMove, SimStart
from fprimepy.components.sim.robot import SimRobot

__all__ = (
    "BEHAVIOURS",
    "Behaviour",
    "SimInterruptibleAction",
    "SimMove",
    "SimRobot",
    "SimStart",
    "SimSyncAction",
    "SimUninterruptibleAction",
    "make_behaviour",
)
