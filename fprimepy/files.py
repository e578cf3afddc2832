"""Files that are never half-written (a temporary sibling, then an atomic rename), and files read or
appended to without trusting what the path names.

:func:`read_limited` and :func:`open_append` are for paths a user or a command gives a running
deployment: they refuse what is not a regular file (a FIFO would block forever, ``/dev/zero`` never
ends) without blocking on it, and :func:`read_limited` refuses a file over a stated size.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO, TextIO

from fprimepy.errors import InputError, Location

__all__ = (
    "FileRefusedError",
    "atomic_path",
    "check_replaceable",
    "open_append",
    "open_read",
    "read_limited",
    "size_text",
    "write_atomic",
)

# opening never blocks (a FIFO without a writer) nor makes a terminal ours; POSIX only
_NO_WAIT = getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0)

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class FileRefusedError(InputError):
    """A file :func:`read_limited` or :func:`open_append` will not use; ``reason`` says why
    (``str()`` is ``path: reason``)."""

    def __init__(
        self, path: str | os.PathLike[str], reason: str, *, size: int | None = None
    ) -> None:
        self.path = os.fspath(path)
        self.reason = reason
        self.size = size
        super().__init__(reason, Location(self.path))


def size_text(size: int) -> str:
    """``12 bytes``, ``64 MiB``, ``1.5 KiB``: a size for a message."""
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if size >= scale:
            value = size / scale
            return f"{value:.0f} {unit}" if value == int(value) else f"{value:.1f} {unit}"
    return f"{size} byte" + ("" if size == 1 else "s")


def _not_regular(mode: int) -> str | None:
    if stat.S_ISREG(mode):
        return None
    kind = next((name for test, name in _KINDS if test(mode)), "a special file")
    return f"not a regular file ({kind})"


def _opened(path: str | os.PathLike[str], flags: int) -> int:
    """A descriptor of the regular file at ``path``, opened with ``O_NONBLOCK`` (so that opening a
    FIFO never blocks) then set back to blocking."""
    try:
        found = _not_regular(os.stat(path).st_mode)
    except FileNotFoundError:
        found = None if flags & os.O_CREAT else "no such file"
    except OSError as exc:
        raise FileRefusedError(path, f"cannot open it: {exc.strerror or exc}") from None
    if found is not None:
        raise FileRefusedError(path, found)
    try:
        fd = os.open(path, flags | _NO_WAIT, 0o666)
    except OSError as exc:
        raise FileRefusedError(path, f"cannot open it: {exc.strerror or exc}") from None
    try:
        found = _not_regular(os.fstat(fd).st_mode)  # it may have been replaced since the stat
        if found is not None:
            raise FileRefusedError(path, found)
        os.set_blocking(fd, True)
    except BaseException:
        os.close(fd)
        raise
    return fd


def read_limited(path: str | os.PathLike[str], limit: int) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them.

    Blocking (call it off the event loop for a large limit); never blocks on a FIFO or reads a
    device: the path is checked with ``os.stat`` and opened with ``O_NONBLOCK``.

    Raises:
        FileRefusedError: for a missing or unreadable file, one that is not a regular file (a FIFO,
            a device, a folder), or one larger than ``limit`` bytes (``size`` is then its size).
    """
    fd = _opened(path, os.O_RDONLY)
    with os.fdopen(fd, "rb") as f:
        size = os.fstat(fd).st_size
        if size > limit:
            raise FileRefusedError(path, _too_big(size, limit), size=size)
        try:
            data = f.read(limit + 1)
        except OSError as exc:
            raise FileRefusedError(path, f"cannot read it: {exc.strerror or exc}") from None
    if len(data) > limit:  # it grew since the fstat
        raise FileRefusedError(path, _too_big(len(data), limit, grew=True), size=len(data))
    return data


def _too_big(size: int, limit: int, *, grew: bool = False) -> str:
    over = f"more than the limit of {limit} bytes ({size_text(limit)})"
    return f"{over} (it grew while read)" if grew else f"{size} bytes, {over}"


def check_replaceable(path: str | os.PathLike[str]) -> None:
    """Refuse to write :func:`write_atomic` onto ``path`` unless it is a regular file or absent
    (replacing ``/dev/zero`` or a FIFO with a regular file is never what was meant).

    Raises:
        FileRefusedError: if ``path`` exists and is not a regular file.
    """
    try:
        found = _not_regular(os.stat(path).st_mode)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise FileRefusedError(path, f"cannot write it: {exc.strerror or exc}") from None
    if found is not None:
        raise FileRefusedError(path, found)


def open_read(path: str | os.PathLike[str]) -> BinaryIO:
    """The regular file ``path`` opened to read bytes (never blocking on a FIFO).

    Raises:
        FileRefusedError: for a missing or unreadable file, or one that is not a regular file.
    """
    return os.fdopen(_opened(path, os.O_RDONLY), "rb")


def open_append(path: str | os.PathLike[str]) -> TextIO:
    """The regular file ``path`` (created if missing) opened to append UTF-8 text, flushed at
    every newline, so that what is written survives the process being killed.

    Raises:
        FileRefusedError: if ``path`` is not a regular file (a FIFO, a device) or cannot be opened.
    """
    fd = _opened(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
    return os.fdopen(fd, "a", encoding="utf-8", buffering=1)


@contextmanager
def atomic_path(path: str | os.PathLike[str], *, durable: bool = False) -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` when the block succeeds.

    On an exception the temporary file is removed and ``path`` is left as it was. ``durable``
    also fsyncs the file and its folder (for data that must survive a power cut, e.g. parameters).
    The file gets the usual permissions (not mkstemp's 0600).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent
    )
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        umask = os.umask(0)
        os.umask(umask)
        temporary.chmod(0o666 & ~umask)
        if durable:
            with temporary.open("rb") as f:
                os.fsync(f.fileno())
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    if durable:
        folder = os.open(target.parent, os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)


def write_atomic(path: str | os.PathLike[str], data: str | bytes, *, durable: bool = False) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` atomically; returns the path."""
    with atomic_path(path, durable=durable) as temporary:
        if isinstance(data, bytes):
            temporary.write_bytes(data)
        else:
            temporary.write_text(data, encoding="utf-8")
    return Path(path)
