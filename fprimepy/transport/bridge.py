"""Running work from Zenoh's threads on the event loop's thread.

Zenoh calls back on its own threads; components are not thread-safe, so every delivery is handed to
the event loop. Two paths:

* streams (one-way messages) are coalesced: many samples, one wake-up of the loop
  (:class:`StreamBridge`);
* single items (an incoming sync call, a presence change) go through :class:`LoopDispatcher`. While
  the loop's thread waits for the reply of an outgoing sync call, it runs incoming work *inside the
  wait*, as a local chain of sync calls would run nested on one stack. So node A calling node B,
  whose handler calls back into A (a command that emits an event stamped by A's time source), does
  not deadlock. A loop that answers no calls (:attr:`LoopDispatcher.answering` is 0) has no such
  work to run: its outgoing calls may wait inside Zenoh instead (one thread switch fewer).
"""

from __future__ import annotations

import asyncio
import queue
import threading
import time
import weakref
from collections import deque
from collections.abc import Callable
from typing import Any

__all__ = ("WAIT_WORK", "LoopDispatcher", "StreamBridge")

WAIT_WORK = "work"


_dispatchers: weakref.WeakKeyDictionary[asyncio.AbstractEventLoop, LoopDispatcher] = (
    weakref.WeakKeyDictionary()
)


class LoopDispatcher:
    """Runs callables on the loop thread, nested in a pending :meth:`wait` when there is one.

    There is one per event loop (:meth:`of`), shared by every link of that loop, so that two nodes
    in one process (tests) can call each other too.
    """

    @classmethod
    def of(cls, loop: asyncio.AbstractEventLoop) -> LoopDispatcher:
        found = _dispatchers.get(loop)
        if found is None:
            found = _dispatchers[loop] = cls(loop)
        return found

    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self.loop = loop
        self._lock = threading.Lock()
        self._waits: list[queue.SimpleQueue[tuple[str, Any]]] = []
        self.answering = 0
        """How many endpoints (Zenoh queryables) hand incoming calls to this loop: while there are
        none, no work can arrive that an outgoing call would have to run inside its wait."""

    def answer(self, count: int) -> None:
        """``count`` more (or, negative, fewer) endpoints answer calls on this loop."""
        with self._lock:
            self.answering += count

    def submit(self, work: Callable[[], None]) -> None:
        """Run ``work`` on the loop thread soon (any thread may call this)."""
        with self._lock:
            if self._waits:
                self._waits[-1].put((WAIT_WORK, work))
                return
        try:
            self.loop.call_soon_threadsafe(work)
        except RuntimeError:  # the loop has closed: nothing can run any more
            return

    def wait(
        self, start: Callable[[Callable[[tuple[str, Any]], None]], None], timeout: float
    ) -> tuple[str, Any] | None:
        """Call ``start(put)`` and block until something ``put`` an outcome; ``None`` on timeout.

        Called on the loop thread. Work submitted meanwhile runs here, in order.
        """
        inbox: queue.SimpleQueue[tuple[str, Any]] = queue.SimpleQueue()
        with self._lock:
            self._waits.append(inbox)
        try:
            start(inbox.put)
            deadline = time.monotonic() + timeout
            while True:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return None
                try:
                    kind, value = inbox.get(timeout=remaining)
                except queue.Empty:
                    return None
                if kind == WAIT_WORK:
                    value()
                    continue
                return kind, value
        finally:
            with self._lock:
                self._waits.remove(inbox)
            while True:
                try:
                    kind, value = inbox.get_nowait()
                except queue.Empty:
                    break
                if kind == WAIT_WORK:
                    self.submit(value)


class StreamBridge:
    """A Zenoh sample callback that hands payloads to ``consumer`` on the loop, coalescing wake-ups."""

    __slots__ = ("_buf", "_lock", "_scheduled", "consumer", "loop")

    def __init__(self, loop: asyncio.AbstractEventLoop, consumer: Callable[[bytes], None]) -> None:
        self.loop = loop
        self.consumer = consumer
        self._buf: deque[bytes] = deque()
        self._lock = threading.Lock()
        self._scheduled = False

    def __call__(self, sample: Any) -> None:  # a Zenoh thread
        self._buf.append(sample.payload.to_bytes())
        with self._lock:
            if self._scheduled:
                return
            self._scheduled = True
        try:
            self.loop.call_soon_threadsafe(self._drain)
        except RuntimeError:  # the loop has closed
            return

    def _drain(self) -> None:  # the loop
        with self._lock:
            self._scheduled = False
        buf, consumer = self._buf, self.consumer
        while buf:
            consumer(buf.popleft())
