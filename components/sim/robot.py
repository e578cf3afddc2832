"""The stepping component of one simulated robot: moves its vehicle on the runtime's clock.

Every ``period`` seconds it advances the vehicle (:meth:`fprimepy.sim.Vehicle.step`), so under the
virtual clock a simulation runs as fast as the machine allows, in the order of events. Once a
second (``telemetry_period``) it publishes where the robot is, the piece and regions under it and
the actions it performs. Its vehicle is ``vehicle``, by default the robot's ``mission`` name.
"""

from __future__ import annotations

from typing import Any

from fprimepy import F32, PassiveComponent, String, telemetry
from fprimepy.sim import World

__all__ = ("SimRobot",)


class SimRobot(PassiveComponent):
    """Steps one vehicle of the world and publishes its pose as telemetry."""

    X = telemetry(F32, id=0, update="on_change", description="east (map units)")
    Y = telemetry(F32, id=1, update="on_change", description="north (map units)")
    Altitude = telemetry(F32, id=2, update="on_change", description="height above ground (m)")
    Piece = telemetry(String[40], id=3, update="on_change", description="the piece under the robot")
    Regions = telemetry(String[100], id=4, update="on_change", description="its regions")
    ActiveActions = telemetry(String[200], id=5, update="on_change")

    def __init__(
        self,
        name: str,
        *,
        world: World,
        vehicle: str | None = None,
        mission: str = "",
        period: float | None = None,
        telemetry_period: float = 1.0,
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.world = world
        self.mission = mission or vehicle or name
        self.vehicle = world.vehicle(vehicle or self.mission)
        self.period = world.dt if period is None else period
        self.every = max(1, round(telemetry_period / self.period))
        self.ticks = 0

    def on_start(self) -> None:
        self.vehicle.record(self.clock.now())
        self.publish()
        self.spawn(self._steps(), name="step")

    async def _steps(self) -> None:
        # deadlines are multiples of the period from the start, not a running sum, so that times
        # stay round (9.0, not 8.999999999999984) however long the run
        start, k = self.clock.now(), 0
        while True:
            k += 1
            await self.clock.sleep_until(round(start + k * self.period, 6))
            self.tick()

    def tick(self) -> None:
        self.vehicle.step(self.clock.now(), self.period)
        self.ticks += 1
        if self.ticks % self.every == 0:
            self.publish()

    def publish(self) -> None:
        v = self.vehicle
        self.X.write(round(v.x, 1))
        self.Y.write(round(v.y, 1))
        self.Altitude.write(round(v.z, 1))
        piece = v.piece or ""
        self.Piece.write(piece)
        regions = sorted(v.decomposition.piece(piece).regions) if piece else []
        self.Regions.write(",".join(regions))
        self.ActiveActions.write(",".join(sorted(v.actions)))
