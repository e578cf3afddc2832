"""The dictionary browser: the deployment's commands, events, channels and parameters as tables.

``commands [PATTERN]``, ``events [PATTERN]``, ``channels [PATTERN]`` and ``params [PATTERN]`` in
the console show a :class:`Listing`: one row an entry, with its id (opcode), name and types. A
pattern keeps the names that contain it (in any case), or that match it as a glob when it has
``*``, ``?`` or ``[``.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Iterable

from rich.cells import cell_len
from rich.text import Text

from fprimepy.gds.dictionary import Arg, Dictionary
from fprimepy.gds.records import Wrapped, type_name, value_text, wrap_hanging

__all__ = ("KINDS", "Listing", "grid", "matches")

#: what each listing is of, by its verb
KINDS = ("commands", "events", "channels", "params")


def matches(name: str, pattern: str | None) -> bool:
    """Whether ``name`` contains ``pattern`` (any case), or matches it as a glob."""
    if not pattern:
        return True
    if any(c in pattern for c in "*?["):
        return fnmatch.fnmatchcase(name.lower(), pattern.lower())
    return pattern.lower() in name.lower()


def _args(args: Iterable[Arg]) -> str:
    return ", ".join(f"{a.name}: {a.type_name}" for a in args) or "-"


class Listing(Wrapped):
    """The ``kind`` entries (one of :data:`KINDS`) of a dictionary whose names match ``pattern``."""

    def __init__(self, dictionary: Dictionary, kind: str, pattern: str | None = None) -> None:
        if kind not in KINDS:
            raise ValueError(f"no listing of {kind!r}; one of {', '.join(KINDS)}")
        self.dictionary = dictionary
        self.kind = kind
        self.pattern = pattern

    def rows(self) -> tuple[tuple[str, ...], list[tuple[str, ...]], int]:
        """The column headings, the rows that match, and how many entries of the kind there are."""
        d = self.dictionary
        if self.kind == "commands":
            header: tuple[str, ...] = ("opcode", "command", "kind", "arguments")
            total = len(d.commands)
            rows: list[tuple[str, ...]] = [
                (f"{c.opcode:#06x}", c.name, c.kind, _args(c.args))
                for c in sorted(d.commands.values(), key=lambda c: c.opcode)
                if matches(c.name, self.pattern)
            ]
        elif self.kind == "events":
            header = ("id", "event", "severity", "arguments")
            total = len(d.events)
            rows = [
                (f"{e.id:#06x}", e.name, e.severity.name, _args(e.args))
                for e in sorted(d.events.values(), key=lambda e: e.id)
                if matches(e.name, self.pattern)
            ]
        elif self.kind == "channels":
            header = ("id", "channel", "type", "update", "description")
            total = len(d.channels)
            rows = [
                (
                    f"{c.id:#06x}",
                    c.name,
                    type_name(c.type),
                    c.update,
                    c.description,
                )
                for c in sorted(d.channels.values(), key=lambda c: c.id)
                if matches(c.name, self.pattern)
            ]
        else:
            header = ("id", "parameter", "type", "default")
            total = len(d.params)
            rows = [
                (f"{p.id:#06x}", p.name, type_name(p.type), value_text(p.default, p.type))
                for p in sorted(d.params.values(), key=lambda p: p.id)
                if matches(p.name, self.pattern)
            ]
        return header, rows, total

    def heading(self, shown: int, total: int) -> Text:
        where = f" matching {self.pattern!r}" if self.pattern else ""
        return Text(f"{self.kind}{where}: {shown} of {total}", style="bold")

    def lines(self, width: int) -> list[Text]:
        header, rows, total = self.rows()
        out = wrap_hanging(self.heading(len(rows), total), width, 2)
        if rows:
            out += grid(header, rows, width)
        return out


def _trimmed(lines: list[Text]) -> list[Text]:
    for line in lines:
        line.rstrip()  # in place: the padding of an empty last column
    return lines


MIN_LAST = 16  # the last column narrower than this: it goes under the others


def grid(header: tuple[str, ...], rows: list[tuple[str, ...]], width: int) -> list[Text]:
    """Rows in columns two spaces apart, the last one wrapped in the room the others leave; when
    that room is narrower than :data:`MIN_LAST`, the first two columns, and the others under them.
    """
    widths = [max(cell_len(r[i]) for r in (header, *rows)) for i in range(len(header) - 1)]
    at = sum(widths) + 2 * len(widths)
    beside = width - at >= MIN_LAST
    if not beside:
        widths = widths[:2]
    out: list[Text] = []
    for number, row in enumerate((header, *rows)):
        line = Text(style="bold" if number == 0 else "")
        for i, (cell, w) in enumerate(zip(row, widths, strict=False)):
            line.append(cell.ljust(w + 2), style="cyan" if i == 0 and number else "")
        if beside:
            line.append(row[-1])
            out += _trimmed(wrap_hanging(line, width, at))
            continue
        out += _trimmed(wrap_hanging(line, width, 8))
        rest = "  ".join(c for c in row[len(widths) :] if c)
        if rest:
            out += wrap_hanging(Text(" " * 8 + rest, style=line.style), width, 8)
    return out
