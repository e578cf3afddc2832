"""The parameter database (F Prime's ``Svc.PrmDb``), stored in F Prime's file format.

The file is a big-endian CRC32 of the records (``zlib.crc32(records) ^ 0xFFFFFFFF``, as fprime-gds's
``fprime-prm-write`` writes it), then one record per parameter: ``0xA5``, a U32 record size
(4 + value size), the U32 parameter id and the serialized value. It is written atomically (a
temporary file, fsync, rename). A damaged file is reported with an event and the table starts empty,
so every component uses its defaults; so is a path that is not a regular file (a FIFO, ``/dev/zero``:
refused without opening it for a blocking read) or a file over :data:`MAX_PARAMETER_FILE_BYTES`.
The file is read at setup, before anything runs; ``PRM_SAVE_FILE`` writes it in a worker thread
(:meth:`~fprimepy.core.clock.Clock.to_thread`), so the deployment keeps running meanwhile, and
refuses a table whose file would be over the limit (``PrmFileWriteError``).
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path
from typing import Any, NoReturn

from fprimepy import (
    U32,
    ActiveComponent,
    CmdResponse,
    CommandError,
    ParamValid,
    Severity,
    String,
    async_input,
    command,
    event,
    guarded_input,
)
from fprimepy.core.fw import PrmGet, PrmSet
from fprimepy.files import (
    FileRefusedError,
    check_replaceable,
    read_limited,
    size_text,
    write_atomic,
)

__all__ = ("MAX_PARAMETER_FILE_BYTES", "PrmDb", "read_parameter_file", "write_parameter_file")

DELIMITER = 0xA5
MAX_PARAMETER_FILE_BYTES = 1 << 20  # 1 MiB: the largest parameter file read or written


class ParameterFileError(ValueError):
    """A parameter file could not be read; ``stage`` says what was wrong."""

    def __init__(self, stage: str, record: int) -> None:
        self.stage, self.record = stage, record
        super().__init__(f"{stage} (record {record})")


def encode_parameters(table: dict[int, bytes]) -> bytes:
    records = b"".join(
        struct.pack(">BII", DELIMITER, 4 + len(value), pid) + value
        for pid, value in sorted(table.items())
    )
    return struct.pack(">I", zlib.crc32(records) ^ 0xFFFFFFFF) + records


def decode_parameters(data: bytes) -> dict[int, bytes]:
    """The table in a parameter file's bytes.

    Raises:
        ParameterFileError: if the CRC, a delimiter or a record size is wrong.
    """
    if len(data) < 4:
        raise ParameterFileError("file shorter than its CRC", 0)
    (crc,) = struct.unpack_from(">I", data)
    records = data[4:]
    if zlib.crc32(records) ^ 0xFFFFFFFF != crc:
        raise ParameterFileError("CRC mismatch", 0)
    table: dict[int, bytes] = {}
    offset, number = 0, 0
    while offset < len(records):
        number += 1
        if len(records) - offset < 9:
            raise ParameterFileError("truncated record header", number)
        delimiter, size, pid = struct.unpack_from(">BII", records, offset)
        if delimiter != DELIMITER:
            raise ParameterFileError(f"bad delimiter {delimiter:#x}", number)
        if size < 4 or offset + 5 + size > len(records):
            raise ParameterFileError(f"bad record size {size}", number)
        table[pid] = records[offset + 9 : offset + 5 + size]
        offset += 5 + size
    return table


def read_parameter_file(path: Path, limit: int = MAX_PARAMETER_FILE_BYTES) -> dict[int, bytes]:
    """The table in the parameter file ``path``.

    Raises:
        FileRefusedError: if it is not a regular file of at most ``limit`` bytes.
        ParameterFileError: if its contents are damaged.
    """
    return decode_parameters(read_limited(path, limit))


def write_parameter_file(path: Path, table: dict[int, bytes]) -> None:
    """Write atomically: a temporary file in the same folder, fsync, rename, fsync the folder."""
    write_atomic(path, encode_parameters(table), durable=True)


class PrmDb(ActiveComponent):
    """Holds every parameter's serialized value; ``PRM_SAVE_FILE`` writes them to ``path``."""

    def __init__(
        self, name: str, *, path: str | None = None, save_on_shutdown: bool = True, **kwargs: Any
    ) -> None:
        super().__init__(name, **kwargs)
        self.path = Path(path) if path else None
        self.save_on_shutdown = save_on_shutdown
        self.table: dict[int, bytes] = {}
        self._dirty = False

    def setup(self) -> None:
        """Read the file before the components load their parameters (F Prime's readParameters phase)."""
        if self.path is None or not self.path.exists():
            return
        try:
            self.table = read_parameter_file(self.path)
        except ParameterFileError as exc:
            self.table = {}
            self.PrmFileReadError(str(self.path), exc.stage, exc.record)
            return
        except FileRefusedError as exc:
            self.table = {}
            self.PrmFileReadError(str(self.path), exc.reason, 0)
            return
        self.PrmFileLoadComplete(len(self.table))

    @guarded_input(PrmGet, size=32)
    def getPrm(self, index: int, id: int) -> tuple[ParamValid, bytes]:
        value = self.table.get(id)
        if value is None:
            return ParamValid.INVALID, b""
        return ParamValid.VALID, value

    @async_input(PrmSet, size=32, queue_full="block")
    def setPrm(self, index: int, id: int, value: bytes) -> None:
        added = id not in self.table
        self.table[id] = bytes(value)
        self._dirty = True
        if added:
            self.PrmIdAdded(id)
        else:
            self.PrmIdUpdated(id)

    @command(opcode=0, kind="async")
    async def PRM_SAVE_FILE(self) -> None:
        """Write every parameter to the parameter file."""
        data = self._encoded()
        assert self.path is not None
        try:
            await self.clock.to_thread(write_atomic, self.path, data, durable=True)
        except OSError as exc:
            self._write_failed(f"cannot write it: {exc.strerror or exc}")
        self._saved()

    def _encoded(self) -> bytes:
        """The file's bytes; refused (an event, EXECUTION_ERROR) without a path, over the limit,
        or when the path is not a regular file (a device, a FIFO: it would be replaced)."""
        if self.path is None:
            raise ValueError(f"{self.name} has no parameter file path")
        try:
            check_replaceable(self.path)
        except FileRefusedError as exc:
            self._write_failed(exc.reason)
        data = encode_parameters(self.table)
        if len(data) > MAX_PARAMETER_FILE_BYTES:
            self._write_failed(
                f"{len(data)} bytes, more than the limit of {MAX_PARAMETER_FILE_BYTES} bytes "
                f"({size_text(MAX_PARAMETER_FILE_BYTES)})"
            )
        return data

    def _write_failed(self, reason: str) -> NoReturn:
        self.PrmFileWriteError(str(self.path), reason)
        raise CommandError(CmdResponse.EXECUTION_ERROR, reason)

    def _saved(self) -> None:
        self._dirty = False
        self.PrmFileSaveComplete(len(self.table))

    def shutdown(self) -> None:
        """Save what changed (blocking: the deployment has stopped)."""
        if not (self.save_on_shutdown and self._dirty and self.path is not None):
            return
        try:
            write_atomic(self.path, self._encoded(), durable=True)
        except CommandError:
            return  # reported
        except OSError as exc:
            self.PrmFileWriteError(str(self.path), f"cannot write it: {exc.strerror or exc}")
            return
        self._saved()

    @event(
        Severity.WARNING_HI, "Parameter file {} unreadable: {} at record {}; using defaults", id=0
    )
    def PrmFileReadError(self, file: String[200], stage: String[80], record: U32) -> None: ...

    @event(Severity.ACTIVITY_HI, "Parameter file loaded: {} records", id=1)
    def PrmFileLoadComplete(self, records: U32) -> None: ...

    @event(Severity.ACTIVITY_HI, "Parameter file saved: {} records", id=2)
    def PrmFileSaveComplete(self, records: U32) -> None: ...

    @event(Severity.ACTIVITY_LO, "Parameter id {x} added", id=3)
    def PrmIdAdded(self, id: U32) -> None: ...

    @event(Severity.ACTIVITY_LO, "Parameter id {x} updated", id=4)
    def PrmIdUpdated(self, id: U32) -> None: ...

    @event(Severity.WARNING_HI, "Parameter file {} not written: {}", id=5)
    def PrmFileWriteError(self, file: String[200], reason: String[120]) -> None: ...
