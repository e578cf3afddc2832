"""Simulated actions: the three kinds of action (thesis table 3-1) driving a simulated robot.

An action component of the simulator is one of :class:`SimSyncAction`,
:class:`SimUninterruptibleAction` and :class:`SimInterruptibleAction` (the kind the specification
declares), with a :class:`Behaviour` saying what the action does to the robot:

============  ======================================================================
``mark``      nothing physical: the start is marked on the map (a wake-up signal)
``descend``   an aircraft descends to ``altitude`` (attack, thesis §5.2.2)
``climb``     an aircraft climbs back to its cruise altitude (attack_over)
``photo``     renders the scene around the robot to a PNG (take_photo)
``fetch``     drives to the region another robot sent, works there ``work_time``
              seconds, and comes back to where it started (any_region, §5.3); the
              arrival and the return are events (``ACTION_PROGRESS``)
``alarm``     sounds until stopped (alarm, example 4-2)
============  ======================================================================

A synchronous action only does the instantaneous part (a descent is commanded, not awaited).
"""

from __future__ import annotations

import asyncio
from collections.abc import Mapping
from typing import Any, ClassVar

from fprimepy import Severity, String, event
from fprimepy.components.mission import (
    Action,
    InterruptibleAction,
    SyncAction,
    UninterruptibleAction,
)
from fprimepy.components.mission.ports import ACT_STOP
from fprimepy.sim import Quadrotor, Vehicle, World

__all__ = (
    "BEHAVIOURS",
    "Alarm",
    "Behaviour",
    "Climb",
    "Descend",
    "Fetch",
    "Mark",
    "Photo",
    "SimInterruptibleAction",
    "SimSyncAction",
    "SimUninterruptibleAction",
    "make_behaviour",
)


class Behaviour:
    """What an action does to its robot: ``begin`` at once; ``run`` the rest (asynchronous kinds)."""

    name: ClassVar[str] = "mark"
    kinds: ClassVar[tuple[str, ...]] = ("sync", "async_interruptible", "async_uninterruptible")

    def __init__(self, **options: Any) -> None:
        self.options = dict(options)

    def begin(self, action: _Simulated) -> None:
        action.mark("action", f"{action.action} started")

    async def run(self, action: _Simulated) -> None:
        await action.clock.sleep(action.duration)

    def stopped(self, action: _Simulated) -> None:
        """The action was stopped before it ended."""


class Mark(Behaviour):
    """A wake-up or any action with no physical effect: marked on the map where it happened."""


class Descend(Behaviour):
    name = "descend"

    def begin(self, action: _Simulated) -> None:
        super().begin(action)
        self._level = action.aircraft().set_altitude(float(self.options.get("altitude", 5.0)))

    async def run(self, action: _Simulated) -> None:
        await self._level


class Climb(Descend):
    name = "climb"

    def begin(self, action: _Simulated) -> None:
        Behaviour.begin(self, action)
        aircraft = action.aircraft()
        self._level = aircraft.set_altitude(float(self.options.get("altitude", aircraft.cruise)))


class Photo(Behaviour):
    name = "photo"
    kinds = ("sync", "async_uninterruptible")

    def begin(self, action: _Simulated) -> None:
        from fprimepy.sim.render import render_photo
        from fprimepy.sim.world import Photo as Taken

        world, v, now = action.world, action.vehicle, action.clock.now()
        path = world.photo_path(v.name, now)
        render_photo(world, v.name, path, t=now, radius=float(self.options.get("radius", 80.0)))
        world.photos.append(Taken(now, v.name, path))
        action.mark("photo", f"{action.action}: {path.name}")

    async def run(self, action: _Simulated) -> None:
        return None


class Fetch(Behaviour):
    """Go to ``target_region`` the shortest way, work there, come back to the starting point."""

    name = "fetch"
    kinds = ("async_interruptible", "async_uninterruptible")

    def begin(self, action: _Simulated) -> None:
        v = action.vehicle
        self._home = v.piece
        v.hold(action.name)
        target = action.target_region or "?"
        action.mark("action", f"{action.action} started: to {target}")

    async def run(self, action: _Simulated) -> None:
        v = action.vehicle
        try:
            if action.target_region:
                v.go_to_piece(action.target_region)
                await v.arrival()
                action.mark("work", f"{action.action}: at {action.target_region}")
                work = float(self.options.get("work_time", 2.0))
                action.ACTION_PROGRESS(
                    action.mission,
                    action.action,
                    f"arrived at {action.target_region}, working there {work:g} s",
                )
                await action.clock.sleep(work)
            if self._home is not None:
                v.go_to_piece(self._home)
                await v.arrival()
                action.ACTION_PROGRESS(action.mission, action.action, f"back at {self._home}")
        finally:
            v.release()

    def stopped(self, action: _Simulated) -> None:
        action.vehicle.halt()
        action.vehicle.release()


class Alarm(Behaviour):
    """Sounds from its start until it is stopped (an uninterruptible alarm sounds ``duration``)."""

    name = "alarm"

    async def run(self, action: _Simulated) -> None:
        action.mark_started()
        if action.interruptible:
            await asyncio.Event().wait()  # until the executor stops it
        await action.clock.sleep(action.duration)


BEHAVIOURS: dict[str, type[Behaviour]] = {
    b.name: b for b in (Mark, Descend, Climb, Photo, Fetch, Alarm)
}


def make_behaviour(spec: str | Mapping[str, Any]) -> Behaviour:
    """A behaviour from its name or ``{do: name, option: value...}``.

    Raises:
        ValueError: for an unknown name.
    """
    options: dict[str, Any] = {}
    if isinstance(spec, str):
        name = spec
    else:
        options = {k: v for k, v in spec.items() if k != "do"}
        name = str(spec.get("do", "mark"))
    if name not in BEHAVIOURS:
        raise ValueError(f"unknown action behaviour {name!r} (known: {', '.join(BEHAVIOURS)})")
    return BEHAVIOURS[name](**options)


class _Simulated(Action):
    """The parts common to the simulated actions: the world, the robot, the behaviour."""

    __fprimepy_abstract__ = True

    def __init__(
        self,
        name: str,
        *,
        world: World,
        vehicle: str | None = None,
        behaviour: Behaviour | str | Mapping[str, Any] = "mark",
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.world = world
        self.vehicle: Vehicle = world.vehicle(vehicle or self.mission)
        self.behaviour = (
            behaviour if isinstance(behaviour, Behaviour) else make_behaviour(behaviour)
        )
        if self.kind_name not in self.behaviour.kinds:
            raise ValueError(
                f"action {self.action} is {self.kind_name}, which the {self.behaviour.name!r} behaviour "
                f"cannot be (it can be {', '.join(self.behaviour.kinds)}); see the scenario's actions"
            )

    @property
    def kind_name(self) -> str:
        """The kind as a specification names it: sync, async_interruptible, async_uninterruptible."""
        if not self.asynchronous:
            return "sync"
        return "async_interruptible" if self.interruptible else "async_uninterruptible"

    def aircraft(self) -> Quadrotor:
        if not isinstance(self.vehicle, Quadrotor):
            raise TypeError(
                f"{self.name}: {self.behaviour.name} needs an aircraft, not a {self.vehicle.kind}"
            )
        return self.vehicle

    def mark(self, kind: str, label: str) -> None:
        self.world.mark(self.clock.now(), self.vehicle.name, kind, label)

    def act(self, flag: int) -> bool:
        if flag == ACT_STOP:
            self.vehicle.actions.discard(self.action)
        return super().act(flag)

    def _start(self) -> bool:
        if not self.running:
            self.vehicle.actions.add(self.action)
        return super()._start()

    def on_stop(self) -> None:
        self.mark("stopped", f"{self.action} stopped")
        self.behaviour.stopped(self)

    @event(Severity.ACTIVITY_HI, "[{}] {}: {}.", id=3)
    def ACTION_PROGRESS(self, mission: String[40], action: String[40], what: String[120]) -> None:
        """A step of a behaviour ("[ResCar] any_region: arrived at p11, working there 3 s.")."""


class SimSyncAction(_Simulated, SyncAction):
    """A synchronous action: the behaviour's instantaneous part, inside the executor's step."""

    def perform(self) -> None:
        self.behaviour.begin(self)


class SimUninterruptibleAction(_Simulated, UninterruptibleAction):
    """Runs the behaviour on its own task to the end; cannot be stopped."""

    async def perform(self) -> None:
        self.behaviour.begin(self)
        await self.behaviour.run(self)


class SimInterruptibleAction(_Simulated, InterruptibleAction):
    """Runs the behaviour on its own task until it ends or the executor stops it."""

    async def perform(self) -> None:
        self.behaviour.begin(self)
        await self.behaviour.run(self)
