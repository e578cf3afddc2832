"""The command sequencer (F Prime's ``Svc.CmdSequencer``) for fprimepy's plain-text sequences.

``CS_RUN(fileName)`` reads and checks the whole file against the deployment's dictionary (a bad
line is reported by the ``CS_FileInvalid`` event as ``file:line:col: message`` and the command
fails with EXECUTION_ERROR, with nothing sent), then runs it in the background: each command goes
out of ``comCmdOut`` (connect it to the dispatcher's ``seqCmdBuff[k]``) at its time on the
runtime's clock, and its response comes back on ``cmdResponseIn`` (from ``seqCmdStatus[k]``). A
response other than OK stops the sequence. ``CS_CANCEL`` stops it. Wiring::

    - cmdSeq.comCmdOut -> cmdDisp.seqCmdBuff[0]
    - cmdDisp.seqCmdStatus[0] -> cmdSeq.cmdResponseIn
"""

from __future__ import annotations

import asyncio
import itertools
from typing import Any

from fprimepy import (
    U32,
    ActiveComponent,
    CmdResponse,
    CommandError,
    Severity,
    String,
    command,
    event,
    output,
    sync_input,
    telemetry,
)
from fprimepy.core.fw import Cmd, CmdResponsePort
from fprimepy.errors import InputError, Location
from fprimepy.files import read_limited
from fprimepy.topology.dictionary import CommandDef, Dictionary
from fprimepy.topology.sequence import Sequence, Step, parse_sequence, run_sequence

__all__ = ("MAX_SEQUENCE_BYTES", "CmdSequencer", "read_sequence")

MAX_SEQUENCE_BYTES = 1 << 20  # 1 MiB: the largest sequence file CS_RUN reads


def read_sequence(path: str, dictionary: Dictionary) -> Sequence:
    """Read and check a sequence file (blocking).

    Raises:
        InputError: if it is not a regular file of at most :data:`MAX_SEQUENCE_BYTES` bytes of
            UTF-8 text (a :class:`~fprimepy.files.FileRefusedError` for the first two), or at the
            first bad line.
    """
    data = read_limited(path, MAX_SEQUENCE_BYTES)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"not UTF-8 text (byte {exc.start} is {data[exc.start]:#04x})", Location(path)
        ) from None
    return parse_sequence(text, dictionary, path)


class CmdSequencer(ActiveComponent):
    """Runs one command sequence at a time."""

    comCmdOut = output(Cmd)

    CS_LoadCommands = telemetry(U32, id=0, description="Sequences loaded")
    CS_CommandsExecuted = telemetry(U32, id=1, description="Sequence commands that answered OK")
    CS_Errors = telemetry(U32, id=2, update="on_change", description="Sequences that failed")

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.dictionary: Dictionary | None = None
        self._seq = itertools.count(1)
        self._waiting: dict[int, asyncio.Future[CmdResponse]] = {}
        self._task_running = False
        self._cancel: asyncio.Event | None = None
        self.loaded = 0
        self.executed = 0
        self.errors = 0

    def setup(self) -> None:
        topology = getattr(self.runner, "topology", None)
        if topology is not None:
            self.dictionary = Dictionary.from_topology(topology)

    # ------------------------------------------------------------------ the Ground interface
    def now(self) -> float:
        return float(self.time())

    async def sleep(self, seconds: float) -> None:
        await self.clock.sleep(seconds)

    async def send_encoded(self, definition: CommandDef, args: bytes) -> CmdResponse:
        seq = next(self._seq)
        future: asyncio.Future[CmdResponse] = asyncio.get_running_loop().create_future()
        self._waiting[seq] = future
        self.comCmdOut(definition.opcode, seq, args)
        return await future

    @sync_input(CmdResponsePort)
    def cmdResponseIn(self, index: int, opcode: int, seq: int, response: CmdResponse) -> None:
        future = self._waiting.pop(seq, None)
        if future is not None and not future.done():
            future.set_result(CmdResponse(response))

    # ------------------------------------------------------------------ commands
    @command(opcode=0, kind="async")
    async def CS_RUN(self, fileName: String[240]) -> None:
        """Check a sequence file and run it in the background."""
        if self._task_running:
            self.CS_SequenceBusy(fileName)
            raise CommandError(CmdResponse.BUSY, "a sequence is running")
        if self.dictionary is None:
            raise CommandError(CmdResponse.EXECUTION_ERROR, "no deployment dictionary")
        try:
            sequence = await self.clock.to_thread(read_sequence, fileName, self.dictionary)
        except InputError as exc:
            line = exc.location.line if exc.location is not None and exc.location.line else 0
            self.CS_FileInvalid(fileName, line, str(exc))
            self.errors += 1
            self.CS_Errors.write(self.errors)
            raise CommandError(CmdResponse.EXECUTION_ERROR, str(exc)) from None
        self.loaded += 1
        self.CS_LoadCommands.write(self.loaded)
        self.CS_SequenceLoaded(fileName, len(sequence))
        self._task_running = True
        self._cancel = asyncio.Event()
        self.spawn(self._run(fileName, sequence, self._cancel), name=f"sequence {fileName}")

    @command(opcode=1, kind="async")
    def CS_CANCEL(self) -> None:
        """Stop the running sequence."""
        if not self._task_running or self._cancel is None:
            self.CS_NoSequenceActive()
            raise CommandError(CmdResponse.EXECUTION_ERROR, "no sequence is running")
        self._cancel.set()

    async def _run(self, file: str, sequence: Sequence, cancel: asyncio.Event) -> None:
        def step(s: Step, response: CmdResponse, at: float) -> None:
            if response is CmdResponse.OK:
                self.executed += 1
                self.CS_CommandsExecuted.write(self.executed)
                self.CS_CommandComplete(file, s.line, s.command.opcode)
            else:
                self.CS_CommandError(file, s.line, s.command.opcode, response)

        runner = asyncio.ensure_future(run_sequence(sequence, self, on_step=step))
        stopper = asyncio.ensure_future(cancel.wait())
        try:
            await asyncio.wait((runner, stopper), return_when=asyncio.FIRST_COMPLETED)
            if not runner.done():
                runner.cancel()
                await asyncio.gather(runner, return_exceptions=True)
                self.CS_SequenceCanceled(file)
                return
            result = runner.result()
            if result.failed is None:
                self.CS_SequenceComplete(file)
            else:
                self.errors += 1
                self.CS_Errors.write(self.errors)
        finally:
            stopper.cancel()
            await asyncio.gather(stopper, return_exceptions=True)
            self._task_running = False
            self._waiting.clear()

    # ------------------------------------------------------------------ events
    @event(Severity.ACTIVITY_HI, "Sequence file {} loaded: {} command(s)", id=0)
    def CS_SequenceLoaded(self, fileName: String[240], commands: U32) -> None: ...

    @event(Severity.WARNING_HI, "Sequence file {} is invalid at line {}: {}", id=1)
    def CS_FileInvalid(self, fileName: String[240], line: U32, error: String[240]) -> None: ...

    @event(Severity.ACTIVITY_LO, "Sequence {} line {}: opcode {x} completed", id=2)
    def CS_CommandComplete(self, fileName: String[240], line: U32, opcode: U32) -> None: ...

    @event(Severity.WARNING_HI, "Sequence {} line {}: opcode {x} failed with {}", id=3)
    def CS_CommandError(
        self, fileName: String[240], line: U32, opcode: U32, response: CmdResponse
    ) -> None: ...

    @event(Severity.ACTIVITY_HI, "Sequence file {} complete", id=4)
    def CS_SequenceComplete(self, fileName: String[240]) -> None: ...

    @event(Severity.WARNING_LO, "Sequence file {} canceled", id=5)
    def CS_SequenceCanceled(self, fileName: String[240]) -> None: ...

    @event(Severity.WARNING_LO, "No sequence is running", id=6)
    def CS_NoSequenceActive(self) -> None: ...

    @event(Severity.WARNING_LO, "Sequence {} refused: another sequence is running", id=7)
    def CS_SequenceBusy(self, fileName: String[240]) -> None: ...
