"""The runtime's clock: every timer, rate group and simulator step waits on it.

:class:`RealClock` follows the event loop's monotonic time. :class:`VirtualClock` only moves when told
to (:meth:`VirtualClock.advance`) or, with ``autojump=True``, jumps to the next deadline whenever every
task is blocked (as trio's ``MockClock(autojump_threshold=0)``), so that simulations run faster than
real time and tests are deterministic.

Every clock also has an ``epoch``: the Unix time of its zero. :meth:`Clock.workstation_time`
(``epoch + now()``) is what time tags carry (F Prime's ``TB_WORKSTATION_TIME``). For the real clock
the epoch is the wall-clock time at the moment it is first read, so its time tags are Unix time, as
F Prime's ``Svc.PosixTime`` gives; unlike a fresh ``time.time()`` for each tag they never go
backwards when the system clock is stepped. A virtual clock's epoch is whatever it is given: 0 by
default (time tags are then the seconds since the start, which keeps tests and simulations
deterministic); ``fprimepy run --virtual-time`` gives it the wall-clock time at the start of the run.

Blocking work (reading or writing a file) runs off the event loop with :meth:`Clock.to_thread`, so
that it never stalls the other components. On a virtual clock time does not move while such work is
in progress (neither :meth:`VirtualClock.advance` nor the autojump passes a deadline before it
returns), so it takes no virtual time and a simulation stays deterministic however long the work
takes on the machine. The work runs in a daemon thread of its own, so that a process asked to stop
does not wait for it (``asyncio.run`` waits for the threads of the loop's default executor).
"""

from __future__ import annotations

import asyncio
import contextlib
import contextvars
import heapq
import itertools
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import ParamSpec, TypeVar

__all__ = ("Clock", "RealClock", "VirtualClock", "settle")

P = ParamSpec("P")
R = TypeVar("R")


class Clock(ABC):
    """A source of time in seconds and a way to sleep until a moment of it."""

    @property
    @abstractmethod
    def epoch(self) -> float:
        """The Unix time (seconds since 1970 UTC) of the clock's zero."""

    @abstractmethod
    def now(self) -> float:
        """Seconds since the clock's zero (the deployment's start)."""

    def workstation_time(self) -> float:
        """Unix seconds now, on this clock: ``epoch + now()`` (what time tags carry)."""
        return self.epoch + self.now()

    @abstractmethod
    async def sleep_until(self, deadline: float) -> None:
        """Return once :meth:`now` is at least ``deadline``."""

    async def sleep(self, seconds: float) -> None:
        await self.sleep_until(self.now() + max(0.0, seconds))

    async def to_thread(self, func: Callable[P, R], /, *args: P.args, **kwargs: P.kwargs) -> R:
        """``func(*args, **kwargs)`` in a worker thread (as :func:`asyncio.to_thread`, but a daemon
        thread of its own), so that the event loop and every other component keep running while it
        blocks (file I/O). A virtual clock does not move until it returns (it takes no virtual
        time). ``func`` must end by itself: a thread cannot be stopped (cancelling the awaiting
        task only drops its result).
        """
        return await _in_thread(func, *args, **kwargs)


async def _in_thread(func: Callable[P, R], /, *args: P.args, **kwargs: P.kwargs) -> R:
    """:func:`asyncio.to_thread` in a daemon thread of its own: awaiting it can be cancelled, and
    the process can end, while ``func`` still runs (its result is then dropped)."""
    loop = asyncio.get_running_loop()
    future: asyncio.Future[R] = loop.create_future()
    context = contextvars.copy_context()

    def settle_future(result: R | None, error: BaseException | None) -> None:
        if future.done():
            return
        if error is not None:
            future.set_exception(error)
        else:
            future.set_result(result)  # type: ignore[arg-type]  # R when there is no error

    def run() -> None:
        try:
            result = context.run(func, *args, **kwargs)
        except BaseException as exc:  # handed to the awaiting task
            outcome: tuple[R | None, BaseException | None] = (None, exc)
        else:
            outcome = (result, None)
        with contextlib.suppress(RuntimeError):  # the loop has closed: nobody waits any more
            loop.call_soon_threadsafe(settle_future, *outcome)

    name = getattr(func, "__qualname__", "work")
    threading.Thread(target=run, name=f"fprimepy to_thread {name}", daemon=True).start()
    return await future


class RealClock(Clock):
    """Wall-clock time, read from the running event loop's monotonic clock.

    Its zero is the first reading (inside the running loop); its epoch is the Unix time then.
    """

    def __init__(self) -> None:
        self._start: float | None = None
        self._epoch = 0.0

    @property
    def epoch(self) -> float:
        if self._start is None:
            self.now()
        return self._epoch

    def now(self) -> float:
        t = asyncio.get_running_loop().time()
        if self._start is None:
            self._start, self._epoch = t, time.time()
        return t - self._start

    async def sleep_until(self, deadline: float) -> None:
        await asyncio.sleep(max(0.0, deadline - self.now()))


def _ready_count(loop: asyncio.AbstractEventLoop) -> int:
    ready = getattr(loop, "_ready", None)
    return len(ready) if ready is not None else 0


async def settle(max_rounds: int = 10_000) -> None:
    """Yield to the event loop until no callback is ready to run (every task waits on something)."""
    loop = asyncio.get_running_loop()
    for _ in range(max_rounds):
        await asyncio.sleep(0)
        if _ready_count(loop) == 0:
            await asyncio.sleep(0)
            if _ready_count(loop) == 0:
                return


class VirtualClock(Clock):
    """Time that moves only when advanced. Sleepers are woken in deadline order (FIFO among equals).

    ``epoch`` is the Unix time that virtual second 0 stands for in time tags (default 0: time tags
    are virtual seconds; pass ``time.time()`` for tags a ground system shows as today's date).
    """

    def __init__(self, start: float = 0.0, *, autojump: bool = False, epoch: float = 0.0) -> None:
        self._now = start
        self._epoch = epoch
        self._sleepers: list[tuple[float, int, asyncio.Future[None]]] = []
        self._seq = itertools.count()
        self.autojump = autojump
        self._added = asyncio.Event()
        self._busy = 0  # calls of to_thread in progress: time waits for them
        self._idle = asyncio.Event()
        self._idle.set()

    @property
    def epoch(self) -> float:
        return self._epoch

    def now(self) -> float:
        return self._now

    @property
    def next_deadline(self) -> float | None:
        """The earliest deadline anyone sleeps until, or ``None``."""
        self._drop_cancelled()
        return self._sleepers[0][0] if self._sleepers else None

    def _drop_cancelled(self) -> None:
        while self._sleepers and self._sleepers[0][2].done():
            heapq.heappop(self._sleepers)

    async def sleep_until(self, deadline: float) -> None:
        if deadline <= self._now:
            await asyncio.sleep(0)
            return
        fut: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        heapq.heappush(self._sleepers, (deadline, next(self._seq), fut))
        self._added.set()
        await fut

    async def to_thread(self, func: Callable[P, R], /, *args: P.args, **kwargs: P.kwargs) -> R:
        """``func(*args, **kwargs)`` in a worker thread; time does not move until it returns."""
        self._busy += 1
        self._idle.clear()
        try:
            return await _in_thread(func, *args, **kwargs)
        finally:
            self._busy -= 1
            if not self._busy:
                self._idle.set()

    @property
    def busy(self) -> int:
        """How many :meth:`to_thread` calls are in progress (time waits while there are any)."""
        return self._busy

    async def _settle(self) -> None:
        """:func:`settle`, and wait for the work off the loop: every task is blocked on something
        other than a thread."""
        while True:
            await settle()
            if not self._busy:
                return
            await self._idle.wait()

    def _wake_due(self) -> bool:
        woke = False
        while self._sleepers and self._sleepers[0][0] <= self._now:
            _, _, fut = heapq.heappop(self._sleepers)
            if not fut.done():
                fut.set_result(None)
                woke = True
        return woke

    async def advance(self, seconds: float) -> None:
        """Move time forward by ``seconds``, waking each sleeper at its own deadline, in order.

        Between deadlines the event loop runs until every task is blocked again (and every
        :meth:`to_thread` call has returned), so that the consequences of each wake-up happen
        before the next one.
        """
        target = self._now + seconds
        await self._settle()
        while True:
            self._drop_cancelled()
            if not self._sleepers or self._sleepers[0][0] > target:
                break
            self._now = max(self._now, self._sleepers[0][0])
            self._wake_due()
            await self._settle()
        self._now = target
        await self._settle()

    async def run_autojump(self) -> None:
        """Jump to the next deadline whenever every other task is blocked; runs until cancelled.

        The deployment runs this in its own task group when its clock is virtual and autojumping, so
        a simulation runs as fast as the machine allows while keeping the order of events.
        """
        while True:
            await self._settle()
            deadline = self.next_deadline
            if deadline is None:
                self._added.clear()
                await self._added.wait()
                continue
            self._now = max(self._now, deadline)
            self._wake_due()
