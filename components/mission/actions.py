"""Action execution (thesis §3.4.2, table 3-1): one component per action, speaking the Act protocol.

Subclass one of the three kinds and write only the body, :meth:`Action.perform`:

=====================  ===========  ==================  ============  =======================
kind                   runs         check started       stop          example
=====================  ===========  ==================  ============  =======================
:class:`SyncAction`    once, in     --                  --            take_photo, Start
                       the step
:class:`Interruptible  own task     yes                 yes           Move, alarm, recording
Action`
:class:`Uninterrupti   own task     yes                 --            attack, unloading
bleAction`
=====================  ===========  ==================  ============  =======================

The stand-in body (no override) waits ``duration`` seconds of the runtime's clock, as the thesis's
demonstration actions do (§4.3.2). The templates ``fprimepy generate`` writes for a mission's actions
do the same and then call :meth:`Action.template_done`, so the log says that the action only waited
(``[ResCar] any_region: template action (edit rescar/actions/any_region.py) completed after 1 s``).
"""

from __future__ import annotations

import asyncio
import inspect
from collections.abc import Awaitable
from pathlib import Path
from typing import Any, ClassVar

from fprimepy import F32, PassiveComponent, Severity, String, event, guarded_input
from fprimepy.components.mission.ports import (
    ACT_START,
    ACT_STARTED,
    ACT_STOP,
    ACT_STOPPED,
    Act,
    Move,
    Signal,
)

__all__ = (
    "Action",
    "InterruptibleAction",
    "MoveAction",
    "StartAction",
    "SyncAction",
    "UninterruptibleAction",
)


class _Body:
    """The running body of an asynchronous action: its task and whether its start phase is over."""

    def __init__(self) -> None:
        self.task: asyncio.Task[None] | None = None
        self.launched = False
        self.began = 0.0
        self.started = False
        self.finished = False
        self.stopped = False


class Action(PassiveComponent):
    """Base of the action components: ``actIn(flag) -> bool`` runs the Act protocol for one action."""

    __fprimepy_abstract__ = True
    asynchronous: ClassVar[bool] = True
    interruptible: ClassVar[bool] = True

    def __init__(
        self,
        name: str,
        *,
        mission: str = "",
        action: str = "",
        duration: float = 0.0,
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.mission = mission or name
        self.action = action or name
        self.duration = duration
        self.target_region: str | None = None
        self._body = _Body()

    # -------------------------------------------------------------- user hooks
    def perform(self) -> Awaitable[None] | None:
        """The action itself. The stand-in waits ``duration`` seconds; call :meth:`mark_started` to end
        the start phase of a long-running interruptible action before it returns."""
        if not self.asynchronous:
            return None
        return self.clock.sleep(self.duration)

    def on_stop(self) -> None:
        """Hook: an interruptible action was stopped (clean up here)."""

    def template_done(self, file: str | None = None) -> None:
        """Say in the log that this action is still a generated template that only waited:
        ``[ResCar] any_region: template action (edit FILE) completed after 1 s``.

        ``file`` is the template's source (``__file__``; default: the module of the class), shown
        relative to the current folder when it is inside it.
        """
        path = Path(file or inspect.getfile(type(self))).resolve()
        try:
            shown = str(path.relative_to(Path.cwd()))
        except ValueError:
            shown = str(path)
        elapsed = round(max(0.0, self.clock.now() - self._body.began), 1)
        self.TEMPLATE_ACTION(self.mission, self.action, shown[-200:], elapsed)

    # -------------------------------------------------------------- framework
    def mark_started(self) -> None:
        """The start phase is over (``Act`` flag 1 answers true from now on)."""
        self._body.started = True

    @property
    def running(self) -> bool:
        body = self._body
        return body.launched and not body.finished and not body.stopped

    @guarded_input(Act)
    def actIn(self, index: int, flag: int) -> bool:
        return self.act(flag)

    @guarded_input(Signal)
    def targetIn(self, index: int, name: str, value: bool, region: str) -> None:
        """A region another robot sent with a collaboration signal (e.g. "go where robot A is")."""
        self.target_region = region

    def act(self, flag: int) -> bool:
        body = self._body
        if flag == ACT_START:
            return self._start()
        if flag == ACT_STARTED:
            return body.started or body.finished
        if flag == ACT_STOP:
            if not self.interruptible:
                return False
            if body.task is not None and not body.task.done():
                body.task.cancel()
            body.stopped = True
            return True
        if flag == ACT_STOPPED:
            return (
                not body.launched
                or body.finished
                or (body.stopped and (body.task is None or body.task.done()))
            )
        raise ValueError(f"{self.name}: Act flag must be 0..3, not {flag}")

    def _start(self) -> bool:
        if self.running:
            return True
        self._body = body = _Body()
        body.began = self.clock.now()
        if not self.asynchronous:
            result = self.perform()
            if result is not None:
                raise TypeError(f"{self.name}: a SyncAction's perform() must not be async")
            body.started = body.finished = True
            self.ACTIONFINISHED(self.mission, self.action)
            return True
        body.launched = True
        self.spawn(self._run(body), name=self.action)
        return True

    async def _run(self, body: _Body) -> None:
        body.task = asyncio.current_task()
        if body.stopped:
            return
        try:
            result = self.perform()
            if result is not None:
                await result
        except asyncio.CancelledError:
            self.on_stop()
            raise
        body.started = body.finished = True
        self.ACTIONFINISHED(self.mission, self.action)

    @event(Severity.ACTIVITY_LO, "[{}] Action: {} has finished.", id=0)
    def ACTIONFINISHED(self, mission: String[40], action: String[40]) -> None: ...

    @event(Severity.WARNING_LO, "[{}] {}: template action (edit {}) completed after {g} s", id=2)
    def TEMPLATE_ACTION(
        self, mission: String[40], action: String[40], file: String[200], seconds: F32
    ) -> None: ...


class SyncAction(Action):
    """Runs once, inside the executor's step; cannot be stopped (e.g. take_photo)."""

    __fprimepy_abstract__ = True
    asynchronous = False
    interruptible = False


class InterruptibleAction(Action):
    """Runs on its own task; can be stopped (e.g. an alarm, recording)."""

    __fprimepy_abstract__ = True
    asynchronous = True
    interruptible = True


class UninterruptibleAction(Action):
    """Runs on its own task until done; cannot be stopped (e.g. attack, unloading)."""

    __fprimepy_abstract__ = True
    asynchronous = True
    interruptible = False


class StartAction(UninterruptibleAction):
    """Initialisation before the mission (take-off): the executor waits for it before the first state."""

    def __init__(self, name: str, *, duration: float = 8.0, **kwargs: Any) -> None:
        super().__init__(name, duration=duration, **kwargs)

    async def _run(self, body: _Body) -> None:
        body.task = asyncio.current_task()
        result = self.perform()
        if result is not None:
            await result
        body.started = body.finished = True
        self.STARTFINISHED(self.mission)

    @event(Severity.ACTIVITY_HI, "[{}] Starting actions have finished.", id=1)
    def STARTFINISHED(self, mission: String[40]) -> None: ...


class MoveAction(PassiveComponent):
    """Moves the robot to a region (a piece name): interruptible, ``moveIn(flag, region) -> bool``.

    The stand-in travels for ``travel_time`` seconds; staying where it is takes ``stay_time``. Override
    :meth:`travel` to drive a real or simulated vehicle.
    """

    def __init__(
        self,
        name: str,
        *,
        mission: str = "",
        travel_time: float = 5.0,
        stay_time: float | None = None,
        region: str | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.mission = mission or name
        self.travel_time = travel_time
        self.stay_time = travel_time if stay_time is None else stay_time
        self.region = region
        self.target: str | None = None
        self._task: asyncio.Task[None] | None = None
        self._trip = 0  # the number of the latest START: an older trip that ends changes nothing
        self._moving = False
        self._arrived = False

    async def travel(self, region: str) -> None:
        """Go to ``region``; return on arrival. The stand-in waits; simulators override this."""
        await self.clock.sleep(self.stay_time if region == self.region else self.travel_time)

    @guarded_input(Move)
    def moveIn(self, index: int, flag: int, region: str) -> bool:
        if flag == ACT_START:
            if self.region is None:
                self.region = region  # the first target is where the robot was placed
            if self._moving and self.target == region:
                return True
            self._cancel()
            self._trip += 1
            self.target, self._arrived, self._moving = region, False, True
            self.spawn(self._go(region, self._trip), name=f"move to {region}")
            return True
        if flag == ACT_STARTED:
            return self._arrived and self.target == region
        if flag == ACT_STOP:
            self._cancel()
            self._trip += 1
            self._moving = False
            return True
        if flag == ACT_STOPPED:
            return not self._moving
        raise ValueError(f"{self.name}: Move flag must be 0..3, not {flag}")

    def _cancel(self) -> None:
        if self._task is not None and not self._task.done():
            self._task.cancel()
        self._task = None

    async def _go(self, region: str, trip: int) -> None:
        if trip != self._trip:
            return
        self._task = asyncio.current_task()
        staying = region == self.region
        await self.travel(region)
        if trip != self._trip:
            return
        self.region, self._arrived, self._moving = region, True, False
        if staying:
            self.STAYFINISHED(self.mission, region)
        else:
            self.MOVEFINISHED(self.mission, region)

    @event(Severity.ACTIVITY_LO, "[{}] Arrived at {}.", id=0)
    def MOVEFINISHED(self, mission: String[40], region: String[40]) -> None: ...

    @event(Severity.ACTIVITY_LO, "[{}] Still Stay at {}.", id=1)
    def STAYFINISHED(self, mission: String[40], region: String[40]) -> None: ...
