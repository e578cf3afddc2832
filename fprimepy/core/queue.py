"""The bounded priority queue of queued and active components.

Highest priority first, FIFO among equals (F Prime's ``Os/Generic/PriorityQueue``: a max-heap).
Priority-0 messages, the common case, go through a deque; others through a heap.
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

__all__ = ("Message", "MessageQueue", "QueueStatistics")

Message = tuple[Callable[..., Any], tuple[Any, ...], str]
"""A queued call: the function to run, its arguments, and the name of the port or command."""


@dataclass(frozen=True)
class QueueStatistics:
    """A snapshot of a component queue."""

    depth: int
    """Messages waiting now (including those over capacity from ``block`` senders)."""
    capacity: int
    """The queue size the instance was given."""
    high_water: int
    """The largest depth seen."""
    dropped: int
    """Messages discarded by ``drop`` ports."""
    overflowed: int
    """Messages that met a full queue with the ``block`` or ``hook`` policy."""


class MessageQueue:
    """A bounded queue of :data:`Message` with priorities and a single consumer."""

    def __init__(self, capacity: int) -> None:
        if capacity < 1:
            raise ValueError(f"queue size must be at least 1, not {capacity}")
        self.capacity = capacity
        self._fifo: deque[Message] = deque()
        self._heap: list[tuple[int, int, Message]] = []
        self._seq = itertools.count()
        self._waiter: asyncio.Future[None] | None = None
        self._space: asyncio.Event | None = None
        self.high_water = 0
        self.dropped = 0
        self.overflowed = 0

    def __len__(self) -> int:
        return len(self._fifo) + len(self._heap)

    @property
    def full(self) -> bool:
        return len(self._fifo) + len(self._heap) >= self.capacity

    def put(self, message: Message, priority: int = 0) -> None:
        """Add a message regardless of capacity (callers apply the queue-full policy first)."""
        if priority == 0:
            self._fifo.append(message)
        else:
            heapq.heappush(self._heap, (-priority, next(self._seq), message))
        depth = len(self._fifo) + len(self._heap)
        if depth > self.high_water:
            self.high_water = depth
        waiter = self._waiter
        if waiter is not None:
            self._waiter = None
            if not waiter.done():
                waiter.set_result(None)

    def pop(self) -> Message:
        """The next message (highest priority, oldest first). The queue must not be empty."""
        heap = self._heap
        if heap and (heap[0][0] < 0 or not self._fifo):
            message = heapq.heappop(heap)[2]
        else:
            message = self._fifo.popleft()
        if self._space is not None and len(self._fifo) + len(heap) < self.capacity:
            self._space.set()
        return message

    async def wait_message(self) -> None:
        """Return when the queue holds a message."""
        if self._fifo or self._heap:
            return
        waiter = asyncio.get_running_loop().create_future()
        self._waiter = waiter
        await waiter

    def wake(self) -> None:
        """Wake the consumer even though no message arrived (used to stop it)."""
        waiter = self._waiter
        if waiter is not None and not waiter.done():
            self._waiter = None
            waiter.set_result(None)

    async def wait_space(self, below: int | None = None) -> None:
        """Return when the queue is below capacity (``block`` senders wait on this), or holds
        fewer than ``below`` messages."""
        limit = self.capacity if below is None else min(below, self.capacity)
        while len(self._fifo) + len(self._heap) >= limit:
            if self._space is None:
                self._space = asyncio.Event()
            self._space.clear()
            await self._space.wait()

    def statistics(self) -> QueueStatistics:
        return QueueStatistics(
            len(self), self.capacity, self.high_water, self.dropped, self.overflowed
        )
