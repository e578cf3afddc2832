"""The bounded priority queue of queued and active components.

Highest priority first, FIFO among equals (F Prime's ``Os/Generic/PriorityQueue``: a max-heap).
Priority-0 messages, the common case, go through a deque; others through a heap.

Messages of one port that arrive together (a batch from another node) are queued at once with
:meth:`MessageQueue.put_many`: they take one entry of the deque or heap, a *run*, and are handed
out one by one, so a batch of thousands costs one queue operation and one wake-up of the consumer
instead of one of each per message, and leaves no per-message queue entries for the garbage
collector to walk. Depth, priority order and FIFO order are those of the same messages put one by
one.
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from operator import length_hint
from typing import Any

__all__ = ("Message", "MessageQueue", "QueueStatistics")

Message = tuple[Callable[..., Any], tuple[Any, ...], str]
"""A queued call: the function to run, its arguments, and the name of the port or command."""


class _Run:
    """Messages of one port queued together: ``func(*args)`` for each ``args`` of ``rest``.

    The consumer takes them by iterating ``rest`` (a list iterator: no bookkeeping per message);
    ``counted`` is how many of them the queue's depth still counts, brought up to date by
    :meth:`MessageQueue.settle`.
    """

    __slots__ = ("counted", "func", "in_heap", "name", "rest")

    def __init__(
        self,
        func: Callable[..., Any],
        rest: Iterator[tuple[Any, ...]],
        count: int,
        name: str,
        in_heap: bool,
    ) -> None:
        self.func, self.rest, self.counted, self.name, self.in_heap = (
            func,
            rest,
            count,
            name,
            in_heap,
        )


_Entry = tuple[Callable[..., Any], tuple[Any, ...], str] | _Run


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
        self._fifo: deque[_Entry] = deque()
        self._heap: list[tuple[int, int, _Entry]] = []
        self._seq = itertools.count()
        self._depth = 0  # messages, not entries (a run holds many): see __len__
        self._taking: _Run | None = None  # the run whose messages the consumer iterates
        self._waiter: asyncio.Future[None] | None = None
        self._space: asyncio.Event | None = None
        self.high_water = 0
        self.dropped = 0
        self.overflowed = 0

    def __len__(self) -> int:
        run = self._taking
        if run is None:
            return self._depth
        return self._depth - run.counted + length_hint(run.rest)

    @property
    def full(self) -> bool:
        return len(self) >= self.capacity

    def put(self, message: Message, priority: int = 0) -> None:
        """Add a message regardless of capacity (callers apply the queue-full policy first)."""
        self._add(message, 1, priority)

    def put_many(
        self,
        func: Callable[..., Any],
        arguments: Iterable[tuple[Any, ...]],
        name: str,
        priority: int = 0,
    ) -> None:
        """Add the messages ``(func, args, name)`` for every ``args`` of ``arguments``, in order,
        as that many :meth:`put` calls would, regardless of capacity.

        ``arguments`` is a list (which the queue keeps: do not change it afterwards) or an
        iterator that knows how many items it has left (``operator.length_hint``), such as
        ``struct.Struct.iter_unpack``: then each message is made only when it is taken.
        """
        rest = iter(arguments)
        count = length_hint(rest, -1)
        if count < 0:  # an iterator that does not know its length
            items = list(rest)
            rest, count = iter(items), len(items)
        if count:
            self._add(_Run(func, rest, count, name, priority != 0), count, priority)

    def _add(self, entry: _Entry, count: int, priority: int) -> None:
        if priority == 0:
            self._fifo.append(entry)
        else:
            heapq.heappush(self._heap, (-priority, next(self._seq), entry))
        self._depth += count
        if self._depth > self.high_water:  # an upper bound of the depth while a run is taken
            self.high_water = max(self.high_water, len(self))
        waiter = self._waiter
        if waiter is not None:
            self._waiter = None
            if not waiter.done():
                waiter.set_result(None)

    def _head(self) -> tuple[_Entry, bool] | None:
        """The entry the next message comes from, and whether it is in the heap."""
        heap, fifo = self._heap, self._fifo
        while heap and (heap[0][0] < 0 or not fifo):
            entry = heap[0][2]
            if isinstance(entry, _Run) and not entry.counted and entry is not self._taking:
                heapq.heappop(heap)  # a run that ran out while another was at the head
                continue
            return entry, True
        if fifo:
            return fifo[0], False
        return None

    def _remove_head(self, in_heap: bool) -> None:
        if in_heap:
            heapq.heappop(self._heap)
        else:
            self._fifo.popleft()

    def settle(self) -> None:
        """Count the messages the consumer has taken from the run it iterates, and wake ``block``
        senders if there is room. The consumer calls this when it stops iterating, and before it
        awaits anything (other tasks may then look at the queue)."""
        run = self._taking
        if run is not None:
            left = length_hint(run.rest)
            self._depth -= run.counted - left
            run.counted = left
            if not left:
                self._taking = None
                fifo, heap = self._fifo, self._heap
                if not run.in_heap:
                    if fifo and fifo[0] is run:  # a run of the deque is its head until it ends
                        fifo.popleft()
                elif heap and heap[0][2] is run:
                    heapq.heappop(heap)  # else _head removes it when it comes up
        space = self._space
        if space is not None and self._depth < self.capacity:
            space.set()

    def pop(self) -> Message:
        """The next message (highest priority, oldest first). The queue must not be empty."""
        self.settle()
        head = self._head()
        if head is None:
            raise IndexError("pop from an empty message queue")
        entry, in_heap = head
        if isinstance(entry, _Run):
            message = (entry.func, next(entry.rest), entry.name)
            entry.counted -= 1
            if not entry.counted:
                self._remove_head(in_heap)
                if self._taking is entry:
                    self._taking = None
        else:
            message = entry
            self._remove_head(in_heap)
        self._depth -= 1
        self.settle()
        return message

    def take(self) -> tuple[Callable[..., Any], Iterator[tuple[Any, ...]], str] | None:
        """The next messages to handle, for the consumer's loop (``None`` if there are none):
        ``(func, arguments, name)``, where iterating ``arguments`` takes messages
        ``(func, args, name)`` off the queue one by one, as :meth:`pop` would, for as long as
        they come first: one message, or those of a run. The consumer stops iterating when
        :meth:`preempted`, and calls :meth:`settle` whenever it stops or awaits.
        """
        self.settle()
        head = self._head()
        if head is None:
            return None
        entry, in_heap = head
        if isinstance(entry, _Run):
            self._taking = entry
            return entry.func, entry.rest, entry.name
        self._remove_head(in_heap)
        self._depth -= 1
        self.settle()
        func, args, name = entry
        return func, iter((args,)), name

    def preempted(self) -> bool:
        """Whether the next message is no longer the next one of the run being taken (one of a
        higher priority came). Only a non-empty heap can preempt a run."""
        head = self._head()
        return head is None or head[0] is not self._taking

    async def wait_message(self) -> None:
        """Return when the queue holds a message."""
        if len(self):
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
        while len(self) >= limit:
            if self._space is None:
                self._space = asyncio.Event()
            self._space.clear()
            await self._space.wait()

    def statistics(self) -> QueueStatistics:
        return QueueStatistics(
            len(self), self.capacity, self.high_water, self.dropped, self.overflowed
        )
