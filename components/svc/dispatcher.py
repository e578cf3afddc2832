"""The command dispatcher (F Prime's ``Svc.CommandDispatcher``).

Components register their opcodes through ``compCmdReg[i]``; the dispatcher then routes a command
with that opcode out of ``compCmdSend[i]`` and reports its completion. Commands come in through
``seqCmdBuff[k]`` (from a sequencer or ground link; the response goes back out of
``seqCmdStatus[k]``) or from Python through :meth:`CommandDispatcher.submit`.

A command whose routing call fails (the component is on another node that is not reachable, its
queue refuses the command ...) completes at once with ``EXECUTION_ERROR``, like any other error
(``OpCodeError``; its source and future get the response) and nothing stays pending; the exception
is reported as a ``HandlerFault`` event.

Nothing limits :meth:`~CommandDispatcher.submit` (it queues past capacity, as a ``block`` sender
does): a source outside the components, such as a ground link, waits for
:meth:`~CommandDispatcher.wait_room` first so the queue stays bounded, its commands in half of it.
"""

from __future__ import annotations

import asyncio
import itertools
from typing import Any

from fprimepy import (
    I32,
    U32,
    ActiveComponent,
    CmdResponse,
    Severity,
    String,
    async_input,
    command,
    event,
    guarded_input,
    output,
    telemetry,
)
from fprimepy.core.fw import Cmd, CmdReg, CmdResponsePort

__all__ = ("CommandDispatcher",)

MAX_COMPONENTS = 32


class CommandDispatcher(ActiveComponent):
    """Routes commands by opcode and tracks them to completion."""

    compCmdSend = output(Cmd, size=MAX_COMPONENTS)
    seqCmdStatus = output(CmdResponsePort, size=4)

    CommandsDispatched = telemetry(U32, id=0, description="Commands dispatched")
    CommandErrors = telemetry(U32, id=1, description="Commands that completed with an error")

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.table: dict[int, int] = {}
        self._seq = itertools.count(1)
        self._pending: dict[
            int, tuple[int, int, int | None, asyncio.Future[CmdResponse] | None]
        ] = {}
        self._dispatched = 0
        self._errors = 0

    # -------------------------------------------------------------- registration and routing
    @guarded_input(CmdReg, size=MAX_COMPONENTS)
    def compCmdReg(self, index: int, opcode: int) -> None:
        if opcode in self.table and self.table[opcode] != index:
            self.OpCodeReregistered(opcode, index)
        self.table[opcode] = index
        self.OpCodeRegistered(opcode, index, len(self.table) - 1)

    @async_input(Cmd, size=4, queue_full="block")
    def seqCmdBuff(self, index: int, opcode: int, seq: int, args: Any) -> None:
        self._dispatch(opcode, seq, args, index, None)

    @async_input(CmdResponsePort, queue_full="block")
    def compCmdStat(self, index: int, opcode: int, seq: int, response: CmdResponse) -> None:
        self._complete(opcode, seq, response)

    def _complete(self, opcode: int, seq: int, response: CmdResponse) -> None:
        pending = self._pending.pop(seq, None)
        if response == CmdResponse.OK:
            self.OpCodeCompleted(opcode)
        else:
            self._errors += 1
            self.CommandErrors.write(self._errors)
            self.OpCodeError(opcode, CmdResponse(response))
        if pending is None:
            return
        _, source_seq, source, future = pending
        if source is not None and self.seqCmdStatus.is_connected(source):
            self.seqCmdStatus[source](opcode, source_seq, response)
        if future is not None and not future.done():
            future.set_result(CmdResponse(response))

    def submit(self, opcode: int, args: Any = None) -> asyncio.Future[CmdResponse]:
        """Queue a command from Python (a console, a test, a ground link); the future holds its
        response. It is queued even when the queue is full: see :meth:`wait_room`."""
        future: asyncio.Future[CmdResponse] = asyncio.get_running_loop().create_future()
        self._put("submit", 0, "block", self._dispatch, (opcode, 0, args, None, future))
        return future

    def room(self) -> int:
        """Places left for commands from a source that is no component (0 or less: none).

        Such commands may take half the queue; the other half stays for the responses of the
        commands in progress, so that a component answering a command is not left waiting for
        room behind new commands (and, if the dispatcher waits on that component's queue,
        forever).
        """
        q = self._queue
        assert q is not None
        return self._command_places - len(q)

    async def wait_room(self) -> None:
        """Return once :meth:`room` is positive (what a source that is no component awaits
        before :meth:`submit`, so that it waits instead of growing the queue)."""
        q = self._queue
        assert q is not None
        await q.wait_space(below=self._command_places)

    @property
    def _command_places(self) -> int:
        q = self._queue
        assert q is not None
        return max(1, q.capacity // 2)

    @property
    def pending_commands(self) -> int:
        """Commands dispatched and not yet answered."""
        return len(self._pending)

    def _dispatch(
        self,
        opcode: int,
        source_seq: int,
        args: Any,
        source: int | None,
        future: asyncio.Future[CmdResponse] | None,
    ) -> None:
        port = self.table.get(opcode)
        if port is None or not self.compCmdSend.is_connected(port):
            self.InvalidCommand(opcode)
            self._errors += 1
            self.CommandErrors.write(self._errors)
            if source is not None and self.seqCmdStatus.is_connected(source):
                self.seqCmdStatus[source](opcode, source_seq, CmdResponse.INVALID_OPCODE)
            if future is not None and not future.done():
                future.set_result(CmdResponse.INVALID_OPCODE)
            return
        seq = next(self._seq)
        self._pending[seq] = (opcode, source_seq, source, future)
        self._dispatched += 1
        self.CommandsDispatched.write(self._dispatched)
        self.OpCodeDispatched(opcode, port)
        try:
            self.compCmdSend[port](opcode, seq, args)
        except Exception as exc:  # e.g. a component on a node that is away
            self._complete(opcode, seq, CmdResponse.EXECUTION_ERROR)
            self._fault(f"compCmdSend[{port}]", exc)

    # -------------------------------------------------------------- own commands
    @command(opcode=0)
    def CMD_NO_OP(self) -> None:
        """No-op command: proves the command path works."""
        self.NoOpReceived()

    @command(opcode=1)
    def CMD_NO_OP_STRING(self, arg1: String[40]) -> None:
        """No-op command with a string argument."""
        self.NoOpStringReceived(arg1)

    @command(opcode=2)
    def CMD_TEST_CMD_1(self, arg1: I32, arg2: float, arg3: int) -> None:
        """Test command with three arguments."""
        self.TestCmd1Args(arg1, arg2, arg3)

    @command(opcode=3)
    def CMD_CLEAR_TRACKING(self) -> None:
        """Forget every command still waiting for its response."""
        for _, _, _, future in self._pending.values():
            if future is not None and not future.done():
                future.cancel()
        self._pending.clear()

    # -------------------------------------------------------------- events
    @event(Severity.DIAGNOSTIC, "Opcode {x} registered to port {} slot {}", id=0)
    def OpCodeRegistered(self, Opcode: U32, port: I32, slot: I32) -> None: ...

    @event(Severity.COMMAND, "Opcode {x} dispatched to port {}", id=1)
    def OpCodeDispatched(self, Opcode: U32, port: I32) -> None: ...

    @event(Severity.COMMAND, "Opcode {x} completed", id=2)
    def OpCodeCompleted(self, Opcode: U32) -> None: ...

    @event(Severity.WARNING_HI, "Opcode {x} completed with error {}", id=3)
    def OpCodeError(self, Opcode: U32, error: CmdResponse) -> None: ...

    @event(Severity.WARNING_HI, "Invalid opcode {x} received", id=5)
    def InvalidCommand(self, Opcode: U32) -> None: ...

    @event(Severity.ACTIVITY_HI, "Received a NO-OP command", id=7)
    def NoOpReceived(self) -> None: ...

    @event(Severity.ACTIVITY_HI, "Received a NO-OP string={}", id=8)
    def NoOpStringReceived(self, message: String[40]) -> None: ...

    @event(Severity.ACTIVITY_HI, "TEST_CMD_1 args: I32: {}, F32: {f}, U8: {}", id=9)
    def TestCmd1Args(self, arg1: I32, arg2: float, arg3: int) -> None: ...

    @event(Severity.DIAGNOSTIC, "Opcode {x} re-registered to port {}", id=10)
    def OpCodeReregistered(self, Opcode: U32, port: I32) -> None: ...
