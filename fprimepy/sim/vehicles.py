"""Kinematic robots: they move toward their waypoints at their top speed, one step at a time.

:class:`GroundVehicle` drives on the plane. :class:`Quadrotor` also has an altitude: it takes off to
its cruise altitude, descends (to attack, say) and climbs back, at its climb rate. Nothing here
sleeps or reads a clock: :meth:`Vehicle.step` is given the time, so the same vehicle steps on the
runtime's real or virtual clock. Whoever waits for an arrival gets a future that a step resolves.
"""

from __future__ import annotations

import asyncio
import math
from collections.abc import Sequence
from dataclasses import dataclass

from fprimepy.maps import Decomposition
from fprimepy.sim.routes import XY, locate, route_to

__all__ = ("GroundVehicle", "Quadrotor", "Sample", "Vehicle")


@dataclass(frozen=True)
class Sample:
    """Where a vehicle was at time ``t``, the piece under it and the actions it was performing."""

    t: float
    x: float
    y: float
    z: float
    piece: str | None
    actions: tuple[str, ...] = ()


class Vehicle:
    """A point robot on a decomposed map with a top speed (map units per second)."""

    kind = "vehicle"

    def __init__(
        self,
        name: str,
        decomposition: Decomposition,
        *,
        start: XY,
        speed: float,
        avoid: Sequence[str] = (),
    ) -> None:
        if speed <= 0:
            raise ValueError(f"{name}: speed must be positive, not {speed}")
        self.name = name
        self.decomposition = decomposition
        self.x, self.y = float(start[0]), float(start[1])
        self.z = 0.0
        self.speed = float(speed)
        self.avoid = tuple(avoid)
        self.home = start
        self.waypoints: list[XY] = []
        self.actions: set[str] = set()
        self.samples: list[Sample] = []
        self.held_by: str | None = None  # an action driving the vehicle (Move waits for it)
        self._arrival: list[asyncio.Future[None]] = []
        self._released: list[asyncio.Future[None]] = []

    # ------------------------------------------------------------------ queries
    @property
    def position(self) -> XY:
        return (self.x, self.y)

    @property
    def piece(self) -> str | None:
        """The piece under the vehicle (``None`` outside the map's free pieces)."""
        found = locate(self.decomposition, self.position, avoid=self.avoid)
        return found.name if found is not None else None

    @property
    def moving(self) -> bool:
        return bool(self.waypoints)

    # ------------------------------------------------------------------ commands
    def go_to_piece(self, piece: str) -> list[XY]:
        """Head for the point of ``piece`` along a route through allowed pieces; returns the route."""
        self.waypoints = route_to(self.decomposition, self.position, piece, avoid=self.avoid)
        return list(self.waypoints)

    def halt(self) -> None:
        """Stop where the vehicle is (hover, for an aircraft)."""
        self.waypoints = []
        self._resolve(self._arrival)

    def arrival(self) -> asyncio.Future[None]:
        """A future resolved when the vehicle has no waypoint left."""
        future: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        if not self.waypoints:
            future.set_result(None)
        else:
            self._arrival.append(future)
        return future

    def hold(self, owner: str) -> None:
        """An action takes the vehicle over (the Move component waits until :meth:`release`)."""
        self.held_by = owner

    def release(self) -> None:
        self.held_by = None
        self._resolve(self._released)

    def released(self) -> asyncio.Future[None]:
        future: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        if self.held_by is None:
            future.set_result(None)
        else:
            self._released.append(future)
        return future

    # ------------------------------------------------------------------ stepping
    def step(self, now: float, dt: float) -> None:
        """Advance ``dt`` seconds at top speed along the waypoints, then record a sample."""
        budget = self.speed * dt
        while self.waypoints and budget > 0:
            tx, ty = self.waypoints[0]
            distance = math.hypot(tx - self.x, ty - self.y)
            if distance <= budget:
                self.x, self.y = tx, ty
                budget -= distance
                self.waypoints.pop(0)
            else:
                self.x += (tx - self.x) * budget / distance
                self.y += (ty - self.y) * budget / distance
                budget = 0.0
        if not self.waypoints:
            self._resolve(self._arrival)
        self._step_altitude(dt)
        self.record(now)

    def _step_altitude(self, dt: float) -> None:
        """Ground vehicles have no altitude to change."""

    def record(self, now: float) -> None:
        self.samples.append(
            Sample(now, self.x, self.y, self.z, self.piece, tuple(sorted(self.actions)))
        )

    @staticmethod
    def _resolve(futures: list[asyncio.Future[None]]) -> None:
        for future in futures:
            if not future.done():
                future.set_result(None)
        futures.clear()


class GroundVehicle(Vehicle):
    """A car or a ground robot: drives on the plane (turtlebot3 in the thesis's §5.3)."""

    kind = "ground"


class Quadrotor(Vehicle):
    """An aircraft with an altitude (hector quadrotor in the thesis's §5.2).

    It starts on the ground; :meth:`take_off` climbs to ``altitude``, :meth:`set_altitude` goes to
    any altitude, at ``climb_rate`` (m/s) either way.
    """

    kind = "quadrotor"

    def __init__(
        self,
        name: str,
        decomposition: Decomposition,
        *,
        start: XY,
        speed: float,
        avoid: Sequence[str] = (),
        altitude: float = 20.0,
        climb_rate: float = 2.5,
    ) -> None:
        super().__init__(name, decomposition, start=start, speed=speed, avoid=avoid)
        if altitude <= 0 or climb_rate <= 0:
            raise ValueError(f"{name}: altitude and climb rate must be positive")
        self.cruise = float(altitude)
        self.climb_rate = float(climb_rate)
        self.target_z = 0.0
        self._level: list[asyncio.Future[None]] = []

    def take_off(self) -> asyncio.Future[None]:
        """Climb to the cruise altitude; the future is resolved there."""
        return self.set_altitude(self.cruise)

    def set_altitude(self, z: float) -> asyncio.Future[None]:
        """Climb or descend to ``z``; the future is resolved on reaching it."""
        self.target_z = max(0.0, float(z))
        future: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        if abs(self.z - self.target_z) < 1e-9:
            future.set_result(None)
        else:
            self._level.append(future)
        return future

    def _step_altitude(self, dt: float) -> None:
        delta = self.target_z - self.z
        change = self.climb_rate * dt
        self.z = self.target_z if abs(delta) <= change else self.z + math.copysign(change, delta)
        if abs(self.z - self.target_z) < 1e-9:
            self._resolve(self._level)
