"""Components: the three kinds of F Prime, and the lifecycle the runtime drives.

Lifecycle (the runtime owns the loop; users override the hooks only):

1. ``__init__(name, *, base_id, queue_size, priority, **config)``: configuration, no ports yet.
   Override it to take configuration keywords and call ``super().__init__``.
2. :meth:`Component.setup`: after every connection is made, before anything runs.
3. start: the runtime registers commands, loads parameters, calls :meth:`Component.on_start`
   (may be ``async``) and, for an active component, starts its task; the component is *started*.
4. run: messages are handled (active: by its own task, highest priority first; queued: when
   :meth:`QueuedComponent.dispatch_current_messages` is called; passive: on the caller's task).
5. stop: timers stop, queues drain, then :meth:`Component.shutdown` runs.

A handler that raises while running emits the component's ``HandlerFault`` event (WARNING_HI) and the
component keeps running, unless the deployment's fault policy is ``fatal``.
"""

from __future__ import annotations

import asyncio
import contextvars
import inspect
from collections.abc import Awaitable, Callable, Coroutine, Iterable
from functools import partial
from operator import length_hint
from typing import Any, ClassVar, Literal, Protocol

from fprimepy.core.clock import Clock, RealClock
from fprimepy.core.commands import ArgumentError, CommandSpec
from fprimepy.core.errors import CommandError, GuardReentryError, QueueFullError
from fprimepy.core.events import EventSpec
from fprimepy.core.fw import CmdResponse, EventRecord, ParamValid, Time, TlmRecord
from fprimepy.core.model import DROPPED_CHANNEL, FAULT_EVENT, ComponentModel, Kind, build_model
from fprimepy.core.parameters import Parameter
from fprimepy.core.ports import InputSpec, OutputPort, bind_output
from fprimepy.core.queue import MessageQueue, QueueStatistics
from fprimepy.core.telemetry import Channel
from fprimepy.core.types import deserialize, float_problem, serialize

__all__ = (
    "ActiveComponent",
    "BulkInput",
    "Component",
    "PassiveComponent",
    "QueuedComponent",
    "Runner",
)

FaultPolicy = Literal["event", "fatal"]

_current: contextvars.ContextVar[Component | None] = contextvars.ContextVar(
    "fprimepy_component", default=None
)


class BulkInput(Protocol):
    """What :meth:`Component.input_bulk_callable` returns: queue many messages of one async
    input at once."""

    def __call__(
        self,
        arguments: Iterable[tuple[Any, ...]],
        on_error: Callable[[tuple[Any, ...], Exception], None] | None = None,
    ) -> None: ...


class Runner(Protocol):
    """What runs components: a deployment, or the one-component test harness."""

    @property
    def clock(self) -> Clock:
        """The clock every component of this runner waits on."""

    @property
    def fault_policy(self) -> FaultPolicy:
        """``"event"``: a raising handler emits HandlerFault; ``"fatal"``: the exception propagates."""

    def spawn(self, coro: Coroutine[Any, Any, None], *, name: str) -> None:
        """Run ``coro`` in the runner's task group."""

    def unlogged_event(self, record: EventRecord) -> None:
        """An event from a component whose ``logOut`` is not connected."""


class Component:
    """Base of all components. Subclass :class:`PassiveComponent`, :class:`QueuedComponent` or
    :class:`ActiveComponent`."""

    __fprimepy_abstract__: ClassVar[bool] = True
    __fprimepy_model__: ClassVar[ComponentModel]
    kind: ClassVar[Kind] = "passive"

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.__fprimepy_model__ = build_model(cls, cls.kind)
        # every class gets emitters of its own numbering, inherited events included
        for name, spec in cls.__fprimepy_model__.events.items():
            if name != FAULT_EVENT:
                stub = getattr(cls, name)
                setattr(cls, name, _emitter(spec, getattr(stub, "__fprimepy_declared__", stub)))

    def __init__(
        self, name: str, *, base_id: int = 0, queue_size: int = 16, priority: int = 0
    ) -> None:
        model = type(self).__fprimepy_model__
        self.name = name
        self.base_id = base_id
        self.priority = priority
        self.runner: Runner | None = None
        self._clock: Clock | None = None
        self._guard_held = False
        self._stopping = False
        self._awaiting_handler = False  # an async handler is in progress on the component's task
        self._started = False
        self._blocked_on: list[MessageQueue] = []
        self.current_command: tuple[int, int] | None = None
        # Bound ports, channels and parameters are set as instance attributes (shadowing the
        # class's descriptors), never through ``self.__dict__``: on CPython 3.11, touching an
        # instance's ``__dict__`` turns it into a real dict, and every attribute access of the
        # component (a handler's ``self.count += 1``) becomes about three times slower.
        self._targets: dict[str, list[Callable[..., Any] | None]] = {}
        self._outputs: dict[str, OutputPort] = {}
        for out in model.outputs.values():
            self._targets[out.name] = [None] * out.size
            self._bind(out.name, bind_output(out, name, self._targets[out.name]))
        self._commands: dict[int, CommandSpec] = {
            base_id + (c.opcode or 0): c for c in model.commands.values()
        }
        self._throttle: dict[str, list[float]] = {}
        self.channels: dict[str, Channel] = {}
        for ch in model.channels.values():
            channel = Channel(self, ch, base_id + (ch.id or 0))
            self.channels[ch.name] = channel
            setattr(self, ch.name, channel)
        self.params: dict[str, Parameter] = {}
        for p in model.params.values():
            param = Parameter(p, base_id + (p.id or 0))
            self.params[p.name] = param
            setattr(self, p.name, param)
        self._queue: MessageQueue | None = (
            MessageQueue(queue_size) if self.kind != "passive" else None
        )
        self._timers: list[tuple[float, Callable[[], Any], str, int]] = []

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} base_id={self.base_id:#x}>"

    def __rich_repr__(self) -> Any:
        yield self.name
        yield "kind", self.kind
        yield "base_id", hex(self.base_id)

    # ------------------------------------------------------------------ user hooks
    def setup(self) -> None:
        """Hook: every connection is made; nothing runs yet. Check configuration here."""

    def on_start(self) -> Awaitable[None] | None:
        """Hook: the deployment starts (commands registered, parameters loaded). May be ``async``."""
        return None

    def shutdown(self) -> None:
        """Hook: the deployment stops; the queue has drained. Flush files here."""

    def parameter_updated(self, name: str) -> None:
        """Hook: parameter ``name`` was set by its ``_PRM_SET`` command."""

    def parameters_loaded(self) -> None:
        """Hook: every parameter was loaded at start."""

    # ------------------------------------------------------------------ framework services
    @property
    def model(self) -> ComponentModel:
        return type(self).__fprimepy_model__

    @property
    def clock(self) -> Clock:
        """The runtime's clock (every wait of a component should use it)."""
        if self.runner is not None:
            return self.runner.clock
        if self._clock is None:
            self._clock = RealClock()
        return self._clock

    def start_timer(
        self, period: float, callback: Callable[[], Any], *, name: str = "", priority: int = 0
    ) -> None:
        """Call ``callback`` every ``period`` seconds of the runtime's clock while running.

        On queued and active components each tick is queued as a message (at ``priority``), so the
        callback runs on the component's own task; on passive components it runs on the timer's task.
        Call it from :meth:`setup` or :meth:`__init__`.
        """
        if period <= 0:
            raise ValueError(f"{self.name}: timer period must be positive, not {period}")
        self._timers.append(
            (period, callback, name or getattr(callback, "__name__", "timer"), priority)
        )

    def spawn(self, coro: Coroutine[Any, Any, None], *, name: str = "") -> None:
        """Run ``coro`` in the deployment's task group (structured: it is cancelled at stop)."""
        if self.runner is None:
            coro.close()
            raise RuntimeError(f"{self.name}: spawn() needs a running deployment")
        self.runner.spawn(coro, name=f"{self.name}.{name or 'task'}")

    def statistics(self) -> QueueStatistics | None:
        """The queue's statistics (``None`` for a passive component)."""
        return self._queue.statistics() if self._queue is not None else None

    def throttle_clear(self, event_name: str) -> None:
        """Reset the throttle of an event (F Prime's ``log_<SEV>_<Name>_ThrottleClear()``)."""
        if event_name not in self.model.events:
            raise KeyError(f"{self.name} has no event {event_name!r}")
        self._throttle.pop(event_name, None)

    # ------------------------------------------------------------------ ports
    def input_callable(self, port: str, index: int = 0) -> Callable[..., Any]:
        """What an output port connected to ``port[index]`` calls.

        Raises:
            KeyError: if the component has no such input port.
            IndexError: if ``index`` is outside the port array.
        """
        spec = self.model.inputs[port]
        if not 0 <= index < spec.size:
            raise IndexError(
                f"{self.name}.{port} has {spec.size} port(s); index {index} is out of range"
            )
        handler = (
            getattr(self, spec.handler.__name__)
            if spec.special == ""
            else partial(spec.handler, self)
        )
        if spec.kind == "sync":
            return partial(handler, index)
        if spec.kind == "guarded":
            return partial(self._guarded, spec.name, handler, index)
        return partial(self._enqueue, spec, handler, index)

    def input_bulk_callable(self, port: str, index: int = 0) -> BulkInput | None:
        """For an async input, what a sender of many messages at once calls instead of
        :meth:`input_callable` once per message (the transport link, for a batch from another
        node); ``None`` for a sync or guarded input.

        ``bulk(arguments, on_error)`` queues ``input_callable(port, index)(*args)`` for every
        ``args`` of ``arguments``, in order, with the port's priority and queue-full policy
        applied to each message exactly as those calls would: the messages that fit are queued
        in one operation (:meth:`MessageQueue.put_many`: ``arguments`` is a list, or an
        iterator that knows its length); each one beyond the queue's capacity meets the policy.
        Where one of those calls would raise (``assert``: :class:`QueueFullError`; a raising
        overflow hook), ``on_error(args, exc)`` is called and the next message goes on, as a
        caller catching around each call would; without ``on_error`` the exception propagates
        and the rest are not queued.
        """
        spec = self.model.inputs[port]
        self.input_callable(port, index)  # the same checks of the port and index
        if spec.kind != "async":
            return None
        handler = (
            getattr(self, spec.handler.__name__)
            if spec.special == ""
            else partial(spec.handler, self)
        )
        # the function and its instance, not the bound method: one call fewer per message
        func = getattr(handler, "__func__", None)
        indexed = partial(handler, index) if func is None else partial(func, self, index)
        return partial(self._enqueue_many, spec, handler, index, indexed)

    def connect_output(self, port: str, index: int, target: Callable[..., Any] | None) -> None:
        """Connect output ``port[index]`` to ``target`` (``None`` disconnects it)."""
        targets = self._targets[port]
        if not 0 <= index < len(targets):
            raise IndexError(
                f"{self.name}.{port} has {len(targets)} port(s); index {index} is out of range"
            )
        targets[index] = target
        self._bind(port, bind_output(self.model.outputs[port], self.name, targets))

    def _bind(self, port: str, bound: OutputPort) -> None:
        self._outputs[port] = bound
        setattr(self, port, bound)

    def output(self, port: str) -> OutputPort:
        return self._outputs[port]

    def _guarded(self, port: str, handler: Callable[..., Any], *args: Any) -> Any:
        if self._guard_held:
            raise GuardReentryError(self.name, port)
        self._guard_held = True
        try:
            return handler(*args)
        finally:
            self._guard_held = False

    def _enqueue(self, spec: InputSpec, handler: Callable[..., Any], *args: Any) -> None:
        self._put(spec.name, spec.priority, spec.queue_full, handler, args)

    def _enqueue_many(
        self,
        spec: InputSpec,
        handler: Callable[..., Any],
        index: int,
        indexed: Callable[..., Any],
        arguments: Iterable[tuple[Any, ...]],
        on_error: Callable[[tuple[Any, ...], Exception], None] | None = None,
    ) -> None:
        # ``indexed`` is ``partial(handler, index)``: queued with each message's own arguments,
        # it needs no tuple of (index, *args) per message
        q = self._queue
        assert q is not None
        rest = iter(arguments)
        room = q.capacity - len(q)
        if room >= length_hint(rest, room + 1):  # not knowing its length: listed below
            q.put_many(indexed, rest, spec.name, spec.priority)
            return
        items = list(rest)
        room = max(room, 0)
        q.put_many(indexed, items[:room], spec.name, spec.priority)
        for args in items[room:]:  # beyond capacity: the policy, message by message
            try:
                self._put(spec.name, spec.priority, spec.queue_full, handler, (index, *args))
            except Exception as exc:
                if on_error is None:
                    raise
                on_error(args, exc)

    def _put(
        self, port: str, priority: int, policy: str, func: Callable[..., Any], args: tuple[Any, ...]
    ) -> None:
        q = self._queue
        assert q is not None
        if q._depth >= q.capacity and len(q) >= q.capacity:  # _depth: never below the depth
            if policy == "drop":
                q.dropped += 1
                dropped = self.channels.get(DROPPED_CHANNEL)
                if dropped is not None:
                    dropped.write(q.dropped)
                return
            if policy == "assert":
                raise QueueFullError(self.name, port, q.capacity)
            q.overflowed += 1
            if policy == "hook":
                getattr(self, f"{port}_overflow_hook")(*args)
                return
            sender = _current.get()
            if sender is not None and sender is not self:
                sender._blocked_on.append(q)
        q.put((func, args, port), priority)

    # ------------------------------------------------------------------ running
    def _attach(self, runner: Runner) -> None:
        self.runner = runner

    def _fault(self, handler: str, exc: BaseException) -> None:
        if self.runner is not None and self.runner.fault_policy == "fatal":
            raise exc
        self._log(
            self.model.events[FAULT_EVENT],
            (f"{self.name}.{handler}", f"{type(exc).__name__}: {exc}"),
        )

    def _call(
        self, func: Callable[..., Any], args: tuple[Any, ...], name: str
    ) -> Awaitable[Any] | None:
        try:
            result = func(*args)
        except Exception as exc:  # a fault in one handler becomes an event
            self._fault(name, exc)
            return None
        if result is not None and inspect.isawaitable(result):
            return self._await_handler(result, name)
        return None

    async def _await_handler(self, awaitable: Awaitable[Any], name: str) -> None:
        try:
            await awaitable
        except Exception as exc:
            self._fault(name, exc)

    def register_commands(self) -> None:
        """Send every opcode out of ``cmdRegOut`` (F Prime's ``regCommands()``)."""
        reg = self._outputs.get("cmdRegOut")
        if reg is not None and reg.is_connected():
            for opcode in self._commands:
                reg(opcode)

    def load_parameters(self) -> None:
        """Read every parameter through ``prmGetOut`` (F Prime's ``loadParameters()``)."""
        get = self._outputs.get("prmGetOut")
        for param in self.params.values():
            param.value, param.valid = param.spec.default, ParamValid.DEFAULT
            if get is None or not get.is_connected():
                continue
            valid, data = get(param.id)
            if valid == ParamValid.VALID:
                try:
                    value, end = deserialize(param.spec.type, data)
                except ValueError:
                    continue
                if end == len(data) and float_problem(param.spec.type, value) is None:
                    param.value, param.valid = value, ParamValid.VALID
        self.parameters_loaded()

    async def _run_lifecycle(self, started: asyncio.Future[None]) -> None:
        """Run the component: on_start, then (active) the message loop until stopped and drained."""
        _current.set(self)
        self._started = True
        result = self.on_start()
        if result is not None:
            await result
        started.set_result(None)
        if self.kind == "active":
            await self._serve()

    async def _serve(self) -> None:
        """The active component's task: every queued message, one after the other, until
        stopped. A run of messages queued together (:meth:`MessageQueue.put_many`) is handled in
        one loop over its arguments; a message of higher priority arriving meanwhile comes next.
        A handler that returns an awaitable is awaited before the next message."""
        q = self._queue
        assert q is not None
        heap, blocked, isawaitable = q._heap, self._blocked_on, inspect.isawaitable
        while True:
            while (taken := q.take()) is not None:
                func, batch, name = taken
                try:
                    for args in batch:
                        try:  # self._call(func, args, name), inlined: this runs per message
                            result = func(*args)
                        except Exception as exc:  # a fault in one handler becomes an event
                            self._fault(name, exc)
                            result = None
                        if result is not None and isawaitable(result):
                            q.settle()
                            self._awaiting_handler = True
                            try:
                                await self._await_handler(result, name)
                            finally:
                                self._awaiting_handler = False
                        if blocked:
                            q.settle()
                            await self._wait_unblocked()
                        if heap and q.preempted():
                            break
                finally:
                    q.settle()
            if self._stopping:
                return
            await q.wait_message()

    async def _wait_unblocked(self) -> None:
        while self._blocked_on:
            await self._blocked_on.pop().wait_space()

    def _request_stop(self) -> None:
        self._stopping = True
        if self._queue is not None:
            self._queue.wake()

    async def _run_timer(
        self, period: float, callback: Callable[[], Any], name: str, priority: int
    ) -> None:
        clock = self.clock
        deadline = clock.now() + period
        while True:
            await clock.sleep_until(deadline)
            deadline += period
            if self._queue is not None:
                self._put(f"timer:{name}", priority, "drop", callback, ())
                if self.kind == "queued":
                    continue
            else:
                pending = self._call(callback, (), f"timer:{name}")
                if pending is not None:
                    await pending

    # ------------------------------------------------------------------ commands
    def _cmd_in(self, index: int, opcode: int, seq: int, args: Any) -> None:
        spec = self._commands.get(opcode)
        if spec is None:
            self._respond(opcode, seq, CmdResponse.INVALID_OPCODE)
            return
        try:
            kwargs = spec.decode(args)
        except ArgumentError as exc:
            code = (
                CmdResponse.FORMAT_ERROR if exc.kind == "format" else CmdResponse.VALIDATION_ERROR
            )
            self._respond(opcode, seq, code)
            return
        if spec.kind == "async":
            self._put(
                spec.mnemonic,
                spec.priority,
                spec.queue_full,
                self._run_command,
                (spec, opcode, seq, kwargs),
            )
        elif spec.kind == "guarded":
            self._guarded(spec.mnemonic, self._run_command_now, spec, opcode, seq, kwargs)
        else:
            self._run_command_now(spec, opcode, seq, kwargs)

    def _run_command_now(
        self, spec: CommandSpec, opcode: int, seq: int, kwargs: dict[str, Any]
    ) -> None:
        pending = self._run_command(spec, opcode, seq, kwargs)
        if pending is not None:
            self.spawn(pending, name=spec.mnemonic)

    def _run_command(
        self, spec: CommandSpec, opcode: int, seq: int, kwargs: dict[str, Any]
    ) -> Coroutine[Any, Any, None] | None:
        self.current_command = (opcode, seq)
        try:
            result = spec.handler(self, **kwargs)
            if inspect.isawaitable(result):
                return self._finish_command(result, spec, opcode, seq)
            self._respond(opcode, seq, self._response_of(result))
        except CommandError as exc:
            self._respond(opcode, seq, CmdResponse(exc.response))
        except Exception as exc:
            self._respond(opcode, seq, CmdResponse.EXECUTION_ERROR)
            self._fault(spec.mnemonic, exc)
        finally:
            self.current_command = None
        return None

    async def _finish_command(
        self, result: Awaitable[Any], spec: CommandSpec, opcode: int, seq: int
    ) -> None:
        try:
            self._respond(opcode, seq, self._response_of(await result))
        except CommandError as exc:
            self._respond(opcode, seq, CmdResponse(exc.response))
        except Exception as exc:
            self._respond(opcode, seq, CmdResponse.EXECUTION_ERROR)
            self._fault(spec.mnemonic, exc)

    @staticmethod
    def _response_of(result: Any) -> CmdResponse:
        return CmdResponse.OK if result is None else CmdResponse(result)

    def _respond(self, opcode: int, seq: int, response: CmdResponse) -> None:
        out = self._outputs.get("cmdResponseOut")
        if out is not None and out.is_connected():
            out(opcode, seq, response)

    def _prm_set(self, name: str, value: Any) -> None:
        param = self.params[name]
        problem = float_problem(param.spec.type, value)
        if problem is not None:  # F Prime takes NaN and infinities; a parameter is a number here
            raise CommandError(
                CmdResponse.VALIDATION_ERROR, f"parameter {name}: {value!r} is {problem}"
            )
        param.value, param.valid = value, ParamValid.VALID
        self.parameter_updated(name)

    def _prm_save(self, name: str) -> None:
        out = self._outputs.get("prmSetOut")
        if out is None or not out.is_connected():
            raise CommandError(
                CmdResponse.EXECUTION_ERROR, f"{self.name}.prmSetOut is not connected"
            )
        param = self.params[name]
        out(param.id, serialize(param.spec.type, param.value))

    # ------------------------------------------------------------------ events and telemetry
    def time(self) -> Time:
        """The current time: from ``timeGetOut`` when connected, else the runtime clock's
        workstation time (as the time source gives)."""
        get = self._outputs["timeGetOut"]
        if get.connected[0]:
            t: Time = get()
            return t
        return Time.from_float(self.clock.workstation_time())

    def _log(self, spec: EventSpec, args: tuple[Any, ...]) -> None:
        if spec.throttle is not None and self._throttled(spec):
            return
        record = EventRecord(
            self.base_id + (spec.id or 0),
            self.name,
            spec.name,
            spec.severity,
            self.time(),
            args,
            spec.text(args),
        )
        out = self._outputs["logOut"]
        if out.connected[0]:
            out(record)
        elif self.runner is not None:
            self.runner.unlogged_event(record)

    def _throttled(self, spec: EventSpec) -> bool:
        state = self._throttle.get(spec.name)
        now = self.clock.now()
        if state is None:
            self._throttle[spec.name] = [1, now]
            return False
        if spec.every is not None and now - state[1] >= spec.every:
            self._throttle[spec.name] = [1, now]
            return False
        if state[0] >= (spec.throttle or 0):
            return True
        state[0] += 1
        return False

    def _emit_telemetry(self, channel: Channel, value: Any) -> None:
        out = self._outputs["tlmOut"]
        if out.connected[0]:
            out(TlmRecord(channel.id, self.name, channel.spec.name, self.time(), value))


def _emitter(spec: EventSpec, stub: Callable[..., Any]) -> Callable[..., None]:
    names = [n for n, _ in spec.arguments]

    def emit(self: Component, *args: Any, **kwargs: Any) -> None:
        if kwargs:
            args = args + tuple(kwargs[n] for n in names[len(args) :])
        if len(args) != len(names):
            raise TypeError(
                f"event {self.name}.{spec.name} takes {len(names)} argument(s), got {len(args)}"
            )
        self._log(spec, args)

    emit.__name__ = spec.name
    emit.__doc__ = spec.description
    emit.__fprimepy_declared__ = stub  # type: ignore[attr-defined]  # what subclasses inherit
    return emit


class PassiveComponent(Component):
    """No queue and no task: only sync and guarded inputs, run on the caller's task."""

    __fprimepy_abstract__ = True
    kind = "passive"


class QueuedComponent(Component):
    """A queue but no task: its messages run when :meth:`dispatch_current_messages` is called
    (typically from one of its sync or guarded handlers, such as a rate-group ``schedIn``)."""

    __fprimepy_abstract__ = True
    kind = "queued"

    def dispatch_current_messages(self) -> int:
        """Handle the messages queued now (not those they queue in turn); returns how many."""
        q = self._queue
        assert q is not None
        count = len(q)
        for _ in range(count):
            func, args, name = q.pop()
            pending = self._call(func, args, name)
            if pending is not None:
                self.spawn(_drive(pending), name=name)
        return count

    def dispatch_one(self) -> bool:
        """Handle one queued message; ``False`` when the queue was empty."""
        q = self._queue
        assert q is not None
        if not len(q):
            return False
        func, args, name = q.pop()
        pending = self._call(func, args, name)
        if pending is not None:
            self.spawn(_drive(pending), name=name)
        return True


class ActiveComponent(Component):
    """Its own task and bounded priority queue: async inputs and commands run on that task."""

    __fprimepy_abstract__ = True
    kind = "active"


async def _drive(awaitable: Awaitable[Any]) -> None:
    await awaitable
