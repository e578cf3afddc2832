"""A running deployment: instances connected, started in order, stopped cleanly.

The deployment owns one :class:`asyncio.TaskGroup`: every active component's task, every timer and
every task a component spawns runs in it, so nothing is orphaned and an exception in one propagates
(structured concurrency, as trio's nurseries). ::

    async with Deployment(load_topology("topologies/ref.yaml")).running() as dep:
        response = await dep.command("cmdDisp.CMD_NO_OP")
        await dep.clock.sleep(3.0)
    # here every component has stopped, queues drained, shutdown hooks run

Stopping drains every queue; ``drain_within`` bounds that (in wall-clock seconds, whatever the
deployment's clock): what is still queued then is dropped and counted in
:attr:`Deployment.dropped_at_stop`, so a deployment asked to stop under load (``fprimepy run``
on SIGTERM) ends promptly instead of working through its backlog. :meth:`Deployment.on_stopping`
callbacks run first, so sources outside the components (a ground link) stop feeding the queues.
"""

from __future__ import annotations

import asyncio
import dataclasses
import time
from collections import deque
from collections.abc import AsyncIterator, Callable, Collection, Coroutine
from contextlib import asynccontextmanager
from typing import Any

from fprimepy.core.clock import Clock, RealClock, VirtualClock, settle
from fprimepy.core.commands import CommandSpec
from fprimepy.core.component import Component, FaultPolicy
from fprimepy.core.fw import CmdResponse, EventRecord
from fprimepy.errors import InputError, RuntimeFault
from fprimepy.topology.build import Topology

__all__ = ("CommandEntry", "Deployment", "StartError")


class StartError(RuntimeFault):
    """A component failed while starting; the message names it."""


class CommandEntry:
    """A command of a running deployment, by its absolute opcode and ``instance.MNEMONIC``."""

    __slots__ = ("instance", "opcode", "spec")

    def __init__(self, instance: str, opcode: int, spec: CommandSpec) -> None:
        self.instance, self.opcode, self.spec = instance, opcode, spec

    @property
    def name(self) -> str:
        return f"{self.instance}.{self.spec.mnemonic}"


# Service instances shut down last, in this order, so they still take what the others flush.
_SHUTDOWN_LAST = ("param", "command", "telemetry", "time", "event")


class Deployment:
    """The instances of a :class:`~fprimepy.topology.build.Topology`, connected, and their lifecycle."""

    def __init__(
        self,
        topology: Topology,
        *,
        clock: Clock | None = None,
        fault_policy: FaultPolicy | None = None,
        overrides: dict[str, dict[str, Any]] | None = None,
        instances: Collection[str] | None = None,
        connector: Callable[[Deployment], None] | None = None,
        drain_within: float | None = None,
    ) -> None:
        """``instances``: instantiate only these (default: all); connections between two of them are
        made, the others are left to ``connector``, which is called once the local connections are
        made and before any component is attached or set up (it may add instances and connect
        ports, e.g. to transport proxies). ``drain_within``: at most this many wall-clock seconds
        for the queues to drain when stopping (``None``: until they are empty)."""
        self.topology = topology
        if clock is None:
            clock = VirtualClock(autojump=True) if topology.spec.clock == "virtual" else RealClock()
        self.clock: Clock = clock
        self.fault_policy: FaultPolicy = fault_policy or topology.spec.fault_policy
        local = topology
        if instances is not None:
            keep = {n: s for n, s in topology.spec.instances.items() if n in instances}
            local = dataclasses.replace(
                topology, spec=topology.spec.model_copy(update={"instances": keep})
            )
        self.instances: dict[str, Component] = local.instantiate(overrides)
        self.unlogged: deque[EventRecord] = deque(maxlen=1000)
        self._event_callbacks: list[Callable[[EventRecord], None]] = []
        self._tg: asyncio.TaskGroup | None = None
        self._tasks: set[asyncio.Task[None]] = set()
        self._active: dict[str, asyncio.Task[None]] = {}
        self._stop = asyncio.Event()
        self._stopping: list[Callable[[], None]] = []
        self.drain_within = drain_within
        self.dropped_at_stop = 0
        """Messages still queued ``drain_within`` seconds after stopping began, dropped."""
        self.commands: dict[str, CommandEntry] = {}
        self._connect()
        if connector is not None:
            connector(self)
        for component in self.instances.values():
            component._attach(self)
            for opcode, spec in component._commands.items():
                entry = CommandEntry(component.name, opcode, spec)
                self.commands[entry.name] = entry
        for component in self.instances.values():
            component.setup()

    # -------------------------------------------------------------- building
    def _connect(self) -> None:
        for c in self.topology.connections:
            if c.source not in self.instances or c.target not in self.instances:
                continue
            target = self.instances[c.target].input_callable(c.target_port, c.target_index)
            self.instances[c.source].connect_output(c.source_port, c.source_index, target)

    def __getitem__(self, name: str) -> Component:
        return self.instances[name]

    def pattern_target(self, kind: str) -> Component | None:
        """The instance a pattern (``"command"``, ``"event"`` ...) connects to, if any."""
        name = getattr(self.topology.spec.patterns, kind, None)
        return self.instances.get(name) if name else None

    # -------------------------------------------------------------- Runner protocol
    def spawn(self, coro: Coroutine[Any, Any, None], *, name: str) -> None:
        if self._tg is None:
            coro.close()
            raise RuntimeError(
                f"deployment {self.topology.name} is not running; cannot start {name}"
            )
        task = self._tg.create_task(coro, name=name)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    def unlogged_event(self, record: EventRecord) -> None:
        self.unlogged.append(record)
        for callback in self._event_callbacks:
            callback(record)

    def on_event(self, callback: Callable[[EventRecord], None]) -> None:
        """Call ``callback`` for every event: through the event logger when there is one."""
        logger = self.pattern_target("event")
        subscribe = getattr(logger, "subscribe", None)
        if subscribe is not None:
            subscribe(callback)
        self._event_callbacks.append(callback)

    # -------------------------------------------------------------- running
    @asynccontextmanager
    async def running(self) -> AsyncIterator[Deployment]:
        """Start every component; on exit stop them all cleanly (timers, queues drained, shutdown)."""
        async with asyncio.TaskGroup() as tg:
            self._tg = tg
            try:
                if isinstance(self.clock, VirtualClock) and self.clock.autojump:
                    self.spawn(self.clock.run_autojump(), name="clock.autojump")
                await self._start_all()
                yield self
            finally:
                await self._stop_all()
                self._tg = None

    async def run(self, duration: float | None = None) -> None:
        """Run until :meth:`stop` is called or ``duration`` seconds of the deployment's clock pass."""
        async with self.running():
            await self.until_stopped(duration)

    async def until_stopped(self, duration: float | None = None) -> None:
        """Inside :meth:`running`: return once :meth:`stop` is called or ``duration`` seconds of
        the deployment's clock have passed."""
        if duration is None:
            await self._stop.wait()
            return
        sleeper = asyncio.ensure_future(self.clock.sleep(duration))
        stopper = asyncio.ensure_future(self._stop.wait())
        try:
            await asyncio.wait((sleeper, stopper), return_when=asyncio.FIRST_COMPLETED)
        finally:
            for f in (sleeper, stopper):
                f.cancel()
            await asyncio.gather(sleeper, stopper, return_exceptions=True)

    def stop(self) -> None:
        """Ask :meth:`run` to return (safe from a signal handler)."""
        self._stop.set()

    def on_stopping(self, callback: Callable[[], None]) -> None:
        """Call ``callback`` when the deployment begins to stop, before its queues drain."""
        self._stopping.append(callback)

    async def _start_all(self) -> None:
        for component in self.instances.values():
            component.register_commands()
        for component in self.instances.values():
            component.load_parameters()
        loop = asyncio.get_running_loop()
        for component in self.instances.values():
            started: asyncio.Future[None] = loop.create_future()
            if component.kind == "active":
                assert self._tg is not None
                task = self._tg.create_task(
                    self._guard_start(component, started), name=component.name
                )
                self._active[component.name] = task
                await asyncio.wait((started, task), return_when=asyncio.FIRST_COMPLETED)
                if not started.done():
                    started.cancel()
                    exc = task.exception() if task.done() and not task.cancelled() else None
                    raise StartError(f"{component.name} failed to start: {exc}") from exc
            else:
                try:
                    await component._run_lifecycle(started)
                except Exception as exc:
                    raise StartError(
                        f"{component.name} failed to start: {type(exc).__name__}: {exc}"
                    ) from exc
            for period, callback, name, priority in component._timers:
                self.spawn(
                    component._run_timer(period, callback, name, priority),
                    name=f"{component.name}.{name}",
                )

    async def _guard_start(self, component: Component, started: asyncio.Future[None]) -> None:
        try:
            await component._run_lifecycle(started)
        except Exception as exc:
            if not started.done():
                raise StartError(
                    f"{component.name} failed to start: {type(exc).__name__}: {exc}"
                ) from exc
            raise

    async def _stop_all(self) -> None:
        # 0. sources outside the components stop; 1. timers and spawned tasks stop; 2. queues
        # drain (for at most drain_within seconds); 3. active tasks end; 4. shutdown hooks.
        for callback in self._stopping:
            callback()
        deadline = None if self.drain_within is None else time.monotonic() + self.drain_within
        for task in list(self._tasks):
            task.cancel()
        if self._tasks:
            await asyncio.gather(*self._tasks, return_exceptions=True)
        await self._drain(deadline=deadline)
        for component in self.instances.values():
            component._request_stop()
        # an async handler still waiting (on a timer, on an action) will not finish now that timers
        # and spawned tasks are gone: cancel it, so stopping never hangs
        for name, task in self._active.items():
            if self.instances[name]._awaiting_handler:
                task.cancel()
        if self._active and deadline is not None:
            left = max(0.0, deadline - time.monotonic())
            _, late = await asyncio.wait(self._active.values(), timeout=left)
            for task in late:
                task.cancel()
        if self._active:
            await asyncio.gather(*self._active.values(), return_exceptions=True)
        self._active.clear()
        if deadline is not None and time.monotonic() >= deadline:
            self.dropped_at_stop += self._discard_queued()
        for component in self._shutdown_order():
            await self._drain_now()
            component.shutdown()
        await self._drain_now()

    def _shutdown_order(self) -> list[Component]:
        last = [self.pattern_target(kind) for kind in _SHUTDOWN_LAST]
        services = [c for c in last if c is not None]
        others = [c for c in reversed(self.instances.values()) if c not in services]
        seen: list[Component] = []
        for c in services:
            if c not in seen:
                seen.append(c)
        return others + seen

    async def _drain(self, rounds: int = 1000, *, deadline: float | None = None) -> None:
        """Let active components empty their queues (the loop keeps running), until ``deadline``
        (:func:`time.monotonic`) at most."""
        for _ in range(rounds):
            if deadline is not None and time.monotonic() >= deadline:
                return
            await settle(100 if deadline is not None else 10_000)
            if not any(
                c._queue is not None and len(c._queue)
                for c in self.instances.values()
                if c.kind == "active"
            ):
                return

    def _discard_queued(self) -> int:
        """Empty every queue; returns how many messages were dropped."""
        dropped = 0
        for component in self.instances.values():
            q = component._queue
            while q is not None and len(q):
                q.pop()
                dropped += 1
        return dropped

    async def _drain_now(self) -> None:
        """Run every message still queued anywhere, on this task (after the component tasks ended)."""
        busy = True
        while busy:
            busy = False
            for component in self.instances.values():
                q = component._queue
                while q is not None and len(q):
                    busy = True
                    func, args, name = q.pop()
                    pending = component._call(func, args, name)
                    if pending is not None:
                        await pending

    # -------------------------------------------------------------- commanding
    def command_entry(self, name_or_opcode: str | int) -> CommandEntry:
        """A command by ``instance.MNEMONIC`` or absolute opcode.

        Raises:
            InputError: for an unknown command, with the closest names.
        """
        if isinstance(name_or_opcode, int):
            for entry in self.commands.values():
                if entry.opcode == name_or_opcode:
                    return entry
            raise InputError(f"unknown opcode {name_or_opcode:#x}")
        found = self.commands.get(name_or_opcode)
        if found is None:
            import difflib

            close = difflib.get_close_matches(name_or_opcode, list(self.commands), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"unknown command {name_or_opcode!r}{hint}")
        return found

    async def command(self, name_or_opcode: str | int, args: Any = None) -> CmdResponse:
        """Send a command through the command dispatcher and wait for its response."""
        dispatcher = self.pattern_target("command")
        submit = getattr(dispatcher, "submit", None)
        if submit is None:
            raise RuntimeFault(
                f"deployment {self.topology.name} has no command dispatcher (patterns: command)"
            )
        opcode = (
            name_or_opcode
            if isinstance(name_or_opcode, int)
            else self.command_entry(name_or_opcode).opcode
        )
        response: CmdResponse = await submit(opcode, args)
        return response
