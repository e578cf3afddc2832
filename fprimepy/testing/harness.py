"""The one-component test harness: F Prime's ``<C>TesterBase`` / ``GTestBase`` idioms, in Python.

Every output port of the component under test is connected to the harness, which records what comes
out: command responses, events, telemetry, parameter saves and calls on ordinary output ports. Async
messages are *pumped* explicitly (:meth:`ComponentHarness.dispatch_one` / ``dispatch_all``), so tests
stay deterministic. Time is virtual. ::

    h = ComponentHarness(SignalGen, base_id=0x1000, queue_size=4)
    h.send_cmd("SignalGen_Toggle")
    h.dispatch_all()
    h.assert_cmd_response(0, "SignalGen_Toggle", CmdResponse.OK)
    assert h.events["Toggled"][0].args == (False,)
"""

from __future__ import annotations

import asyncio
import itertools
from collections import defaultdict
from collections.abc import AsyncIterator, Callable, Coroutine
from contextlib import asynccontextmanager
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from fprimepy.core.clock import VirtualClock
from fprimepy.core.component import Component, FaultPolicy
from fprimepy.core.fw import CmdResponse, EventRecord, ParamValid, Time, TlmRecord
from fprimepy.core.types import serialize

__all__ = ("CmdResponseRecord", "ComponentHarness", "History", "PortCall")

C = TypeVar("C", bound=Component)
T = TypeVar("T")

MAX_HISTORY_SIZE = 100_000


@dataclass(frozen=True)
class CmdResponseRecord:
    opcode: int
    mnemonic: str
    seq: int
    response: CmdResponse


@dataclass(frozen=True)
class PortCall:
    """One call seen on an output port: its index, arguments and the harness time."""

    index: int
    args: tuple[Any, ...]
    time: float


class History(Generic[T]):
    """Records in order, also grouped by name: ``h.events.size``, ``h.events["Toggled"][0]``."""

    def __init__(self, key: Callable[[T], str]) -> None:
        self._key = key
        self.all: list[T] = []
        self._by: dict[str, list[T]] = defaultdict(list)

    def add(self, item: T) -> None:
        if len(self.all) >= MAX_HISTORY_SIZE:
            raise AssertionError(f"history is over MAX_HISTORY_SIZE ({MAX_HISTORY_SIZE}); clear it")
        self.all.append(item)
        self._by[self._key(item)].append(item)

    @property
    def size(self) -> int:
        return len(self.all)

    def __len__(self) -> int:
        return len(self.all)

    def __getitem__(self, name: str) -> list[T]:
        return self._by.get(name, [])

    def __iter__(self) -> Any:
        return iter(self.all)

    def names(self) -> list[str]:
        return [self._key(i) for i in self.all]

    def clear(self) -> None:
        self.all.clear()
        self._by.clear()


class ComponentHarness(Generic[C]):
    """Builds one component in isolation with every output port connected to a recorder."""

    def __init__(
        self,
        cls: type[C],
        *,
        name: str = "component",
        base_id: int = 0,
        queue_size: int = 16,
        fault_policy: FaultPolicy = "event",
        init: dict[str, Any] | None = None,
    ) -> None:
        self.clock = VirtualClock()
        self.fault_policy: FaultPolicy = fault_policy
        self.component: C = cls(name, base_id=base_id, queue_size=queue_size, **(init or {}))
        self.component._attach(self)
        self.events: History[EventRecord] = History(lambda r: r.name)
        self.tlm_records: History[TlmRecord] = History(lambda r: r.name)
        self.cmd_responses: list[CmdResponseRecord] = []
        self.registered: list[int] = []
        self.from_port: dict[str, list[PortCall]] = defaultdict(list)
        self.params: dict[int, tuple[ParamValid, bytes]] = {}
        self.saved_params: dict[int, bytes] = {}
        self._handlers: dict[str, Callable[..., Any]] = {}
        self._time: Time | None = None
        self._seq = itertools.count()
        self._tg: asyncio.TaskGroup | None = None
        self._pending: list[Coroutine[Any, Any, None]] = []
        self._connect()
        self.component.setup()
        self.component.register_commands()

    # -------------------------------------------------------------- wiring
    def _connect(self) -> None:
        comp = self.component
        special: dict[str, Callable[..., Any]] = {
            "command reg": lambda index, opcode: self.registered.append(opcode),
            "command resp": self._on_response,
            "event": lambda index, record: self.events.add(record),
            "telemetry": lambda index, record: self.tlm_records.add(record),
            "time get": lambda index: (
                self._time
                if self._time is not None
                else Time.from_float(self.clock.workstation_time())
            ),
            "param get": lambda index, id: self.params.get(id, (ParamValid.INVALID, b"")),
            "param set": lambda index, id, value: self.saved_params.__setitem__(id, bytes(value)),
        }
        for spec in comp.model.outputs.values():
            for index in range(spec.size):
                if spec.special:
                    comp.connect_output(spec.name, index, _bind_index(special[spec.special], index))
                else:
                    comp.connect_output(spec.name, index, self._recorder(spec.name, index))

    def _recorder(self, port: str, index: int) -> Callable[..., Any]:
        def record(*args: Any) -> Any:
            self.from_port[port].append(PortCall(index, args, self.clock.now()))
            handler = self._handlers.get(port)
            return handler(index, *args) if handler is not None else None

        return record

    def _on_response(self, index: int, opcode: int, seq: int, response: CmdResponse) -> None:
        spec = self.component._commands.get(opcode)
        mnemonic = spec.mnemonic if spec is not None else f"{opcode:#x}"
        self.cmd_responses.append(CmdResponseRecord(opcode, mnemonic, seq, CmdResponse(response)))

    def on_from(self, port: str, handler: Callable[..., Any]) -> None:
        """Answer calls on output ``port`` with ``handler(index, *args)`` (F Prime's ``from_<port>_handler``)."""
        if port not in self.component.model.outputs:
            raise KeyError(f"{self.component.name} has no output port {port!r}")
        self._handlers[port] = handler

    # -------------------------------------------------------------- Runner protocol
    def spawn(self, coro: Coroutine[Any, Any, None], *, name: str) -> None:
        if self._tg is None:
            self._pending.append(coro)
            return
        self._tg.create_task(coro, name=name)

    def unlogged_event(self, record: EventRecord) -> None:
        self.events.add(record)

    @asynccontextmanager
    async def running(self) -> AsyncIterator[ComponentHarness[C]]:
        """Run the component's timers (and anything it spawns) on the virtual clock."""
        async with asyncio.TaskGroup() as tg:
            self._tg = tg
            tasks = [
                tg.create_task(self.component._run_timer(*timer), name=f"timer {timer[2]}")
                for timer in self.component._timers
            ]
            for coro in self._pending:
                tasks.append(tg.create_task(coro))
            self._pending.clear()
            try:
                yield self
            finally:
                for task in tasks:
                    task.cancel()
                self._tg = None

    async def advance(self, seconds: float) -> None:
        """Move the virtual clock, waking the component's timers at their deadlines."""
        await self.clock.advance(seconds)

    # -------------------------------------------------------------- driving
    def opcode(self, mnemonic: str) -> int:
        for opcode, spec in self.component._commands.items():
            if spec.mnemonic == mnemonic:
                return opcode
        raise KeyError(f"{type(self.component).__name__} has no command {mnemonic!r}")

    def send_cmd(self, mnemonic: str, *args: Any, seq: int | None = None, **kwargs: Any) -> int:
        """Send a command as the dispatcher would; returns the sequence number used."""
        if args and kwargs:
            raise TypeError("give command arguments either by position or by name")
        cmd_seq = next(self._seq) if seq is None else seq
        self.component._cmd_in(0, self.opcode(mnemonic), cmd_seq, kwargs or list(args))
        return cmd_seq

    def send_raw_cmd(self, opcode: int, args: Any, *, seq: int = 0) -> None:
        """Send a command by absolute opcode with raw arguments (bytes, list or mapping)."""
        self.component._cmd_in(0, opcode, seq, args)

    def invoke(self, port: str, index: int = 0, *args: Any) -> Any:
        """Call input ``port[index]`` as a connected output would (async ports queue the call)."""
        return self.component.input_callable(port, index)(*args)

    def dispatch_one(self) -> bool:
        """Handle the next queued message; ``False`` if the queue was empty."""
        q = self.component._queue
        if q is None:
            raise TypeError(f"{self.component.name} is passive: it has no queue to dispatch")
        if not len(q):
            return False
        func, args, name = q.pop()
        pending = self.component._call(func, args, name)
        if pending is not None:
            self.spawn(_drive(pending), name=name)
        return True

    def dispatch_all(self) -> int:
        """Handle queued messages until the queue is empty; returns how many."""
        count = 0
        while self.dispatch_one():
            count += 1
        return count

    @property
    def queue_depth(self) -> int:
        q = self.component._queue
        return len(q) if q is not None else 0

    # -------------------------------------------------------------- parameters and time
    def param_set(self, name: str, value: Any, valid: ParamValid = ParamValid.VALID) -> None:
        """What the component's ``prmGetOut`` returns for parameter ``name`` (F Prime's ``paramSet_X``)."""
        param = self.component.params[name]
        self.params[param.id] = (valid, serialize(param.spec.type, value))

    def load_parameters(self) -> None:
        self.component.load_parameters()

    def set_time(self, seconds: float) -> None:
        """Fix the time the component's ``timeGetOut`` returns (``None`` to follow the clock again)."""
        self._time = Time.from_float(seconds)

    # -------------------------------------------------------------- histories
    def tlm(self, channel: str) -> list[Any]:
        """The values written to ``channel``, in order."""
        return [r.value for r in self.tlm_records[channel]]

    def event_args(self, name: str) -> list[tuple[Any, ...]]:
        return [r.args for r in self.events[name]]

    def assert_cmd_response(
        self, index: int, mnemonic: str, response: CmdResponse, seq: int | None = None
    ) -> None:
        """F Prime's ``ASSERT_CMD_RESPONSE(index, opcode, seq, response)``."""
        if index >= len(self.cmd_responses):
            raise AssertionError(f"only {len(self.cmd_responses)} command response(s), no #{index}")
        got = self.cmd_responses[index]
        want = (mnemonic, response) if seq is None else (mnemonic, response, seq)
        have = (
            (got.mnemonic, got.response) if seq is None else (got.mnemonic, got.response, got.seq)
        )
        if have != want:
            raise AssertionError(f"command response #{index} is {have}, expected {want}")

    def clear(self) -> None:
        """Forget every history (F Prime's ``clearHistory()``)."""
        self.events.clear()
        self.tlm_records.clear()
        self.cmd_responses.clear()
        self.from_port.clear()
        self.saved_params.clear()


def _bind_index(func: Callable[..., Any], index: int) -> Callable[..., Any]:
    def call(*args: Any) -> Any:
        return func(index, *args)

    return call


async def _drive(awaitable: Any) -> None:
    await awaitable
