"""The time source (F Prime's ``Svc.PosixTime``): answers ``time get`` ports from the runtime's clock.

Time tags are workstation time (``TB_WORKSTATION_TIME``, base 2): Unix seconds and microseconds.
On the real clock that is the wall-clock time (fprime-gds shows today's date); on a virtual clock it
is the clock's epoch plus the virtual seconds (see :mod:`fprimepy.core.clock`).
"""

from __future__ import annotations

from typing import Any

from fprimepy import PassiveComponent, Time, sync_input
from fprimepy.core.fw import TimeGet

__all__ = ("TimeSource",)


class TimeSource(PassiveComponent):
    """``timeGetPort`` returns the clock's workstation time plus ``epoch`` seconds (an offset)."""

    def __init__(self, name: str, *, epoch: float = 0.0, time_base: int = 2, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.epoch = epoch
        self.time_base = time_base

    @sync_input(TimeGet)
    def timeGetPort(self, index: int) -> Time:
        return Time.from_float(self.epoch + self.clock.workstation_time(), base=self.time_base)
