"""A component for the ground-link load tests: its command holds its task until released."""

from __future__ import annotations

import asyncio
from typing import Any

from fprimepy import ActiveComponent, command

__all__ = ("Holder",)


class Holder(ActiveComponent):
    """``HOLD`` waits until :attr:`release` is set, keeping its queue (and whoever blocks on it)
    waiting; its commands block a full queue's sender (the dispatcher)."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.release = asyncio.Event()
        self.held = 0

    @command(opcode=0, kind="async", queue_full="block")
    async def HOLD(self) -> None:
        """Wait for the test to release the component."""
        self.held += 1
        await self.release.wait()
