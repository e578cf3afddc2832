"""The simulated world: the mission's decomposed map, the robots on it, and what happened where.

The world is plain data shared by the simulator components of one deployment (the Move, Start and
action components of every robot, and each robot's stepping component). It also keeps the record
that the pictures are drawn from: every vehicle's trajectory samples, the events marked at the place
they happened, the sensed environment over time, and the photos taken.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from fprimepy.maps import Decomposition
from fprimepy.sim.vehicles import Vehicle

__all__ = ("EnvChange", "Mark", "Photo", "World")


@dataclass(frozen=True)
class Mark:
    """Something that happened to ``vehicle`` at time ``t`` at (x, y): an event of the run."""

    t: float
    vehicle: str
    x: float
    y: float
    kind: str
    label: str


@dataclass(frozen=True)
class EnvChange:
    """Robot ``robot`` senses ``sensor = value`` from time ``t`` on."""

    t: float
    robot: str
    sensor: str
    value: bool


@dataclass(frozen=True)
class Photo:
    t: float
    vehicle: str
    path: Path


@dataclass
class World:
    """The map and the vehicles (by robot title, e.g. ``ResCap``) of one simulation."""

    decomposition: Decomposition
    vehicles: dict[str, Vehicle] = field(default_factory=dict)
    out_dir: Path | None = None
    dt: float = 0.1
    marks: list[Mark] = field(default_factory=list)
    env: list[EnvChange] = field(default_factory=list)
    photos: list[Photo] = field(default_factory=list)

    def add(self, vehicle: Vehicle) -> Vehicle:
        if vehicle.name in self.vehicles:
            raise ValueError(f"the world has a vehicle called {vehicle.name!r} already")
        self.vehicles[vehicle.name] = vehicle
        return vehicle

    def vehicle(self, name: str) -> Vehicle:
        try:
            return self.vehicles[name]
        except KeyError:
            known = ", ".join(self.vehicles) or "none"
            raise KeyError(f"no vehicle {name!r} in the world (vehicles: {known})") from None

    def mark(self, t: float, vehicle: str, kind: str, label: str) -> Mark:
        """Record that ``kind`` happened to ``vehicle`` now, where the vehicle is."""
        v = self.vehicle(vehicle)
        m = Mark(t, vehicle, v.x, v.y, kind, label)
        self.marks.append(m)
        return m

    def sensed(self, t: float, robot: str | None = None) -> dict[str, bool]:
        """What ``robot`` (every robot, for ``None``) senses at time ``t``."""
        now: dict[str, bool] = {}
        for change in self.env:
            if change.t <= t and (robot is None or change.robot == robot):
                key = change.sensor if robot is not None else f"{change.robot}.{change.sensor}"
                now[key] = change.value
        return now

    def photo_path(self, vehicle: str, t: float) -> Path:
        folder = (self.out_dir or Path(".")) / "photos"
        folder.mkdir(parents=True, exist_ok=True)
        return folder / f"{vehicle}-{t:07.2f}s.png"

    @property
    def end(self) -> float:
        """The time of the last sample of any vehicle."""
        return max((v.samples[-1].t for v in self.vehicles.values() if v.samples), default=0.0)
