"""Admission of ground commands to the dispatcher: backpressure, and fairness between connections.

A ground link reads a connection only while :class:`UplinkGate` lets it hand the next command to
the dispatcher; while it waits, nothing more is read from that socket, so a client that sends
faster than the deployment commands fills its own TCP window and waits in ``send`` (backpressure
to TCP) instead of growing the server's memory. A command is admitted when both hold:

* its connection has fewer than ``in_flight`` commands dispatched and not yet answered (each
  connection's :class:`Lane`); and
* the dispatcher's queue has room (``room()``: its free places, less those already promised to
  admitted commands that have not been queued yet).

Connections that wait are served in the order they started waiting, one command each, and a
connection that got its command goes to the back of the line for the next one: round-robin. A
connection at its in-flight bound keeps its place and is skipped until one of its commands is
answered. One connection sending without pause thus gets at most its share of the dispatcher, and
a command from another connection waits behind at most the dispatcher's queue and one command of
each other connection, not behind everything the first one sent.

:meth:`UplinkGate.close` (the deployment is stopping) refuses every later command and wakes the
waiting connections with :class:`GateClosed`.
"""

from __future__ import annotations

import asyncio
import contextlib
import sys
from collections import deque
from collections.abc import Awaitable, Callable

__all__ = ("GateClosed", "Lane", "UplinkGate")


class GateClosed(Exception):
    """The gate takes no more commands (the deployment is stopping)."""


class Lane:
    """One connection at the gate: its commands in flight."""

    __slots__ = ("in_flight",)

    def __init__(self) -> None:
        self.in_flight = 0


class UplinkGate:
    """Lets commands of several connections through to one dispatcher, fairly and bounded.

    ``room()`` gives the free places in the dispatcher's queue, and ``wait_room()`` returns once it
    has some; without them only the per-connection bound applies.
    """

    def __init__(
        self,
        *,
        in_flight: int,
        room: Callable[[], int] | None = None,
        wait_room: Callable[[], Awaitable[None]] | None = None,
    ) -> None:
        if in_flight < 1:
            raise ValueError(f"the in-flight bound must be at least 1, not {in_flight}")
        self.bound = in_flight
        self._room = room
        self._wait_room = wait_room
        self._waiting: deque[tuple[Lane, asyncio.Future[None]]] = deque()
        self._reserved = 0  # places promised to admitted commands not yet queued
        self._watcher: asyncio.Task[None] | None = None
        self.closed = False

    def lane(self) -> Lane:
        """A new connection's lane."""
        return Lane()

    @property
    def waiting(self) -> int:
        """Connections waiting for their turn."""
        return len(self._waiting)

    def _free(self) -> int:
        room = self._room() if self._room is not None else sys.maxsize
        return room - self._reserved

    def try_admit(self, lane: Lane) -> bool:
        """Admit a command of ``lane`` now if nobody waits and there is room (the common case,
        without a wait); the caller queues it at once.

        Raises:
            GateClosed: once the gate is closed.
        """
        if self.closed:
            raise GateClosed
        if self._waiting or lane.in_flight >= self.bound or self._free() <= 0:
            return False
        lane.in_flight += 1
        return True

    async def admit(self, lane: Lane) -> None:
        """Return when a command of ``lane`` may be queued (the caller queues it at once).

        Raises:
            GateClosed: if the gate is closed, before or while waiting.
        """
        if self.try_admit(lane):
            return
        waiter: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        entry = (lane, waiter)
        self._waiting.append(entry)
        self._pump()
        try:
            await waiter
        except asyncio.CancelledError:
            if entry in self._waiting:
                self._waiting.remove(entry)
            elif waiter.done() and not waiter.cancelled() and waiter.exception() is None:
                # admitted, then cancelled before queuing: give the place back
                self._reserved -= 1
                lane.in_flight -= 1
                self._pump()
            raise
        self._reserved -= 1  # the caller queues its command now

    def done(self, lane: Lane) -> None:
        """A command of ``lane`` was answered (or forgotten)."""
        lane.in_flight -= 1
        if self._waiting:
            self._pump()

    def close(self) -> int:
        """Take no more commands; returns how many connections were waiting with one."""
        self.closed = True
        waiting = list(self._waiting)
        self._waiting.clear()
        for _, waiter in waiting:
            if not waiter.done():
                waiter.set_exception(GateClosed())
        if self._watcher is not None:
            self._watcher.cancel()
        return len(waiting)

    # ------------------------------------------------------------------ granting
    def _grant(self) -> bool:
        """Admit waiting lanes in order while there is room; ``True`` if one waits for room."""
        if self.closed:
            return False
        for entry in list(self._waiting):
            lane, waiter = entry
            if waiter.done():  # cancelled while waiting: it leaves the line itself
                continue
            if lane.in_flight >= self.bound:
                continue  # keeps its place until one of its commands is answered
            if self._free() <= 0:
                return True
            self._waiting.remove(entry)
            lane.in_flight += 1
            self._reserved += 1
            waiter.set_result(None)
        return False

    def _pump(self) -> None:
        if self._grant() and self._watcher is None and self._wait_room is not None:
            self._watcher = asyncio.get_running_loop().create_task(self._watch())

    async def _watch(self) -> None:
        """While a lane waits for room in the dispatcher's queue: grant as room appears."""
        assert self._wait_room is not None
        try:
            while not self.closed:
                await self._wait_room()
                await asyncio.sleep(0)  # the lanes admitted last queue their commands
                if not self._grant():
                    return
        finally:
            self._watcher = None

    async def aclose(self) -> None:
        """:meth:`close`, and wait for the watcher to end."""
        self.close()
        watcher = self._watcher
        if watcher is not None:
            with contextlib.suppress(asyncio.CancelledError):
                await watcher
