"""The time source: answers ``time get`` ports from the runtime's clock."""

from __future__ import annotations

from typing import Any

from fprimepy import PassiveComponent, Time, sync_input
from fprimepy.core.fw import TimeGet

__all__ = ("TimeSource",)


class TimeSource(PassiveComponent):
    """``timeGetPort`` returns the runtime clock's time (plus ``epoch`` seconds)."""

    def __init__(self, name: str, *, epoch: float = 0.0, time_base: int = 2, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.epoch = epoch
        self.time_base = time_base

    @sync_input(TimeGet)
    def timeGetPort(self, index: int) -> Time:
        return Time.from_float(self.epoch + self.clock.now(), base=self.time_base)
