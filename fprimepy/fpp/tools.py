"""Running the ``fprime-fpp`` tools (``fpp-check``, ``fpp-to-dict``) and reading their errors.

The tools are the native binaries of the ``fprime-fpp`` package (no Java). They print an error as
the tool name, ``file:line.col``, the source line, a caret and ``error: ...``, then optional notes
and further locations; :func:`parse_diagnostics` turns that into :class:`FppDiagnostic` records.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from fprimepy.errors import InputError

__all__ = ("FppDiagnostic", "FppResult", "find_tool", "fpp_check", "parse_diagnostics", "run_tool")

_LOCATION = re.compile(r"^(?P<file>.+):(?P<line>\d+)\.(?P<col>\d+)$")
_TOOL_HEADER = re.compile(r"^fpp(-[a-z-]+)?$")
TIMEOUT = 120.0


@dataclass(frozen=True)
class FppDiagnostic:
    """One error an FPP tool reported, at ``file:line:col`` (line 0 if it named no place)."""

    file: str
    line: int
    col: int
    message: str
    source_line: str = ""
    notes: tuple[str, ...] = ()

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.col}: " if self.file else ""
        return f"{where}{self.message}"


@dataclass(frozen=True)
class FppResult:
    """What a tool run gave: its exit code, output and parsed errors."""

    tool: str
    returncode: int
    stdout: str
    stderr: str
    diagnostics: tuple[FppDiagnostic, ...]

    @property
    def ok(self) -> bool:
        return self.returncode == 0


def find_tool(name: str) -> Path:
    """The path of an FPP tool: beside the running Python (its venv) first, then on ``PATH``.

    Raises:
        InputError: if the tool is not installed.
    """
    beside = Path(sys.executable).parent / name
    if beside.is_file():
        return beside
    found = shutil.which(name)
    if found is None:
        raise InputError(
            f"{name} not found: install the fprime-fpp package (pip install fprime-fpp)"
        )
    return Path(found)


def parse_diagnostics(text: str) -> tuple[FppDiagnostic, ...]:
    """The errors in an FPP tool's output (see the module docstring for the format).

    A note's further location (``previous occurrence is here:``) is kept as ``file:line:col``.
    """
    lines = text.splitlines()
    found: list[FppDiagnostic] = []
    location: tuple[str, int, int, str] | None = None
    current: FppDiagnostic | None = None
    notes: list[str] = []
    skip = -1
    for i, line in enumerate(lines):
        m = _LOCATION.match(line.strip())
        if m:
            source = lines[i + 1] if i + 1 < len(lines) else ""
            location = (m["file"], int(m["line"]), int(m["col"]), source)
            skip = i + 1
            if current is not None:
                notes.append(f"{m['file']}:{m['line']}:{m['col']}")
            continue
        if line.startswith("error: "):
            if location is not None and notes and notes[-1] == _place(location):
                notes.pop()
            if current is not None:
                found.append(_with_notes(current, notes))
            file, row, col, source = location or ("", 0, 0, "")
            current = FppDiagnostic(file, row, col, line[len("error: ") :], source)
            notes, location = [], None
        elif current is not None and i != skip and line.strip() not in ("", "^"):
            if _TOOL_HEADER.match(line.strip()):
                continue
            notes.append(line.strip())
    if current is not None:
        found.append(_with_notes(current, notes))
    return tuple(found)


def _place(location: tuple[str, int, int, str]) -> str:
    return f"{location[0]}:{location[1]}:{location[2]}"


def _with_notes(d: FppDiagnostic, notes: list[str]) -> FppDiagnostic:
    return FppDiagnostic(d.file, d.line, d.col, d.message, d.source_line, tuple(notes))


def run_tool(name: str, args: Sequence[str], cwd: Path) -> FppResult:
    """Run FPP tool ``name`` with ``args`` in ``cwd``."""
    proc = subprocess.run(
        [str(find_tool(name)), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
        check=False,
    )
    output = proc.stderr + "\n" + proc.stdout
    return FppResult(name, proc.returncode, proc.stdout, proc.stderr, parse_diagnostics(output))


def fpp_check(folder: Path | str, files: Sequence[str]) -> FppResult:
    """``fpp-check`` on ``files`` (paths relative to ``folder``)."""
    return run_tool("fpp-check", list(files), Path(folder))
