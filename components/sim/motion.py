"""Simulated Start (take-off) and Move (fly or drive to a piece) for the built-in simulator.

Both drive the world's vehicle ``vehicle`` (default: the robot's ``mission`` name, e.g. ``ResCar``).
"""

from __future__ import annotations

import asyncio
from typing import Any

from fprimepy.components.mission import MoveAction, StartAction
from fprimepy.sim import Quadrotor, World

__all__ = ("SimMove", "SimStart")


class SimStart(StartAction):
    """Take-off: a quadrotor climbs to its cruise altitude; a ground vehicle waits ``duration``."""

    def __init__(
        self,
        name: str,
        *,
        world: World,
        vehicle: str | None = None,
        duration: float = 1.0,
        **kwargs: Any,
    ) -> None:
        super().__init__(name, duration=duration, **kwargs)
        self.world = world
        self.vehicle = world.vehicle(vehicle or self.mission)

    async def perform(self) -> None:
        if isinstance(self.vehicle, Quadrotor):
            await self.vehicle.take_off()
        else:
            await self.clock.sleep(self.duration)


class SimMove(MoveAction):
    """Moves the vehicle to the point of a piece along the shortest route of allowed pieces.

    Staying where the vehicle is (the target is the piece it arrived at last) stops it and holds
    the position for ``stay_time`` seconds. While an action holds the vehicle (a rescue car's
    ``any_region`` trip) the move waits for it to be released. A new target cancels the trip in
    progress; the next one starts from wherever the vehicle is.
    """

    def __init__(
        self,
        name: str,
        *,
        world: World,
        vehicle: str | None = None,
        stay_time: float = 2.0,
        **kwargs: Any,
    ) -> None:
        title = vehicle or str(kwargs.get("mission") or name)
        kwargs.setdefault("region", world.vehicle(title).piece)
        super().__init__(name, stay_time=stay_time, **kwargs)
        self.world = world
        self.vehicle = world.vehicle(title)
        self.route: list[tuple[float, float]] = []

    async def travel(self, region: str) -> None:
        v = self.vehicle
        try:
            if v.held_by is not None:
                await v.released()
            if region == self.region and v.piece == region:
                v.halt()
                await self.clock.sleep(self.stay_time)
                return
            self.route = v.go_to_piece(region)
            await v.arrival()
        except asyncio.CancelledError:
            if not self._moving and v.held_by is None:
                v.halt()  # stopped (not retargeted): stop where it is
            raise
