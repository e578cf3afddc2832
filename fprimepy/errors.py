"""The one exception hierarchy of fprimepy.

Every error a user can cause derives from :class:`InputError`: the command line prints it as one line
(``file:line:col: message``, optionally followed by the offending line and a caret) and exits with code 2.
Faults while a deployment runs derive from :class:`RuntimeFault` and exit with code 1.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ("FprimepyError", "InputError", "Location", "RuntimeFault", "brief")


@dataclass(frozen=True)
class Location:
    """A place in a user's file: 1-based line and column; either may be unknown."""

    file: str | None = None
    line: int | None = None
    col: int | None = None

    def __str__(self) -> str:
        parts = [self.file or "<input>"]
        if self.line is not None:
            parts.append(str(self.line))
            if self.col is not None:
                parts.append(str(self.col))
        return ":".join(parts)


class FprimepyError(Exception):
    """Base class of every error fprimepy raises on purpose."""


class InputError(FprimepyError):
    """Bad input from the user (a file, a command line, a command): exit code 2, no traceback.

    ``str(error)`` is the one-line form ``file:line:col: message``; :meth:`context` adds the source
    line and a caret under the column when the source text is known.
    """

    def __init__(
        self,
        message: str,
        location: Location | None = None,
        *,
        source_line: str | None = None,
    ) -> None:
        self.message = message
        self.location = location
        self.source_line = source_line
        super().__init__(str(self))

    def __str__(self) -> str:
        if self.location is None:
            return self.message
        return f"{self.location}: {self.message}"

    def context(self) -> str:
        """The one-line message, then the offending line and a caret, when known.

        A long line is shown as the :data:`SHOWN` characters around the column (``...`` where it
        is cut), and a message longer than :data:`LONGEST` is cut in its middle, so that one bad
        line of 30 KB prints a few lines, not 30 KB.
        """
        text = _cut(str(self), LONGEST)
        if self.source_line is None:
            return text
        col = self.location.col if self.location is not None else None
        line, at = _excerpt(self.source_line.rstrip(), col)
        caret = "" if at is None else "\n" + " " * (at - 1) + "^"
        return f"{text}\n{line}{caret}"


#: the most characters of a message :meth:`InputError.context` prints
LONGEST = 400
#: the most characters of a source line :meth:`InputError.context` prints
SHOWN = 100


def _cut(text: str, longest: int) -> str:
    if len(text) <= longest:
        return text
    return text[: longest - 100] + " ... " + text[-95:]


def _excerpt(line: str, col: int | None) -> tuple[str, int | None]:
    """``line`` as printed under a message (tabs as spaces, control characters as U+FFFD, at most
    :data:`SHOWN` characters around ``col``), and where ``col`` is in it."""
    line = "".join(
        " " if c == "\t" else "\ufffd" if ord(c) < 0x20 or 0x7F <= ord(c) < 0xA0 else c
        for c in line
    )
    if len(line) <= SHOWN:
        return line, col
    if col is None:
        return line[: SHOWN - 3] + "...", None
    start = max(0, min(col - 1 - SHOWN // 2, len(line) - SHOWN))
    end = start + SHOWN
    head = "..." if start > 0 else ""
    tail = "..." if end < len(line) else ""
    return head + line[start:end] + tail, col - start + len(head)


def brief(text: str, longest: int = 40) -> str:
    """``repr(text)`` for a message, cut in its middle when longer than ``longest`` characters
    (a name or token of 5,000 characters is shown as its start and end)."""
    if len(text) <= longest:
        return repr(text)
    keep = max(4, longest // 2 - 2)
    return repr(text[:keep]) + "..." + repr(text[-keep:])


class RuntimeFault(FprimepyError):
    """A failure while running (a deployment, a solver): exit code 1."""
