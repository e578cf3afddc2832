"""Framework service components, as F Prime's ``Svc``: dispatcher, event logger, telemetry store,
parameter database, rate groups and time source."""

from components.svc.dispatcher import CommandDispatcher
from components.svc.event_logger import EventLogger
from components.svc.prmdb import PrmDb
from components.svc.rate_group import RateGroup, RateGroupDriver
from components.svc.sequencer import CmdSequencer
from components.svc.telemetry_store import TelemetryStore
from components.svc.time_source import TimeSource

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
