"""The mission control system (thesis chapter 3): global control, logic control, action execution."""

from fprimepy.components.mission.actions import (
    Action,
    InterruptibleAction,
    MoveAction,
    StartAction,
    SyncAction,
    UninterruptibleAction,
)
from fprimepy.components.mission.control import Controller, EnvManager, SimManager, sensor_enum
from fprimepy.components.mission.executor import Assumption, Executor, SignalRule

__all__ = (
    "Action",
    "Assumption",
    "Controller",
    "EnvManager",
    "Executor",
    "InterruptibleAction",
    "MoveAction",
    "SignalRule",
    "SimManager",
    "StartAction",
    "SyncAction",
    "UninterruptibleAction",
    "sensor_enum",
)
