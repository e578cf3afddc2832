"""The one exception hierarchy of fprimepy.

Every error a user can cause derives from :class:`InputError`: the command line prints it as one line
(``file:line:col: message``, optionally followed by the offending line and a caret) and exits with code 2.
Faults while a deployment runs derive from :class:`RuntimeFault` and exit with code 1.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ("FprimepyError", "InputError", "Location", "RuntimeFault")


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
        """The one-line message, then the offending line and a caret, when known."""
        text = str(self)
        if self.source_line is None:
            return text
        caret = ""
        if self.location is not None and self.location.col is not None:
            caret = "\n" + " " * (self.location.col - 1) + "^"
        return f"{text}\n{self.source_line.rstrip()}{caret}"


class RuntimeFault(FprimepyError):
    """A failure while running (a deployment, a solver): exit code 1."""
