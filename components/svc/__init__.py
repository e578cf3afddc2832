"""Framework service components, as F Prime's ``Svc``: dispatcher, event logger, telemetry store,
parameter database, rate groups and time source."""

from fprimepy.components.svc.dispatcher import CommandDispatcher
from fprimepy.components.svc.event_logger import EventLogger
from fprimepy.components.svc.prmdb import PrmDb
from fprimepy.components.svc.rate_group import RateGroup, RateGroupDriver
from fprimepy.components.svc.sequencer import CmdSequencer
from fprimepy.components.svc.telemetry_store import TelemetryStore
from fprimepy.components.svc.time_source import TimeSource

__all__ = (
    "CmdSequencer",
    "CommandDispatcher",
    "EventLogger",
    "PrmDb",
    "RateGroup",
    "RateGroupDriver",
    "TelemetryStore",
    "TimeSource",
)
