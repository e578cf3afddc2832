"""What the console shows, independent of the terminal: the event lines, the telemetry and its
history, the status, a page (a listing in place of the panes), and the console verbs.

:class:`ConsoleState` is testable on its own: :meth:`ConsoleState.execute` runs a console line as
the command line does. The verbs that only change what is shown happen there; a command to send,
a sequence to run or quitting comes back as an :data:`Outcome` for
:class:`~fprimepy.gds.console.ConsoleApp` to do.
"""

from __future__ import annotations

import difflib
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rich.console import RenderableType
from rich.text import Text

from fprimepy.core.fw import EventRecord, Severity, TlmRecord
from fprimepy.errors import InputError
from fprimepy.gds.browser import KINDS, Listing
from fprimepy.gds.codec import convert_argument, split_arguments
from fprimepy.gds.dictionary import CommandDef, Dictionary
from fprimepy.gds.history import ChannelHistory, HistoryTable, HistoryView
from fprimepy.gds.panes import TelemetryPane
from fprimepy.gds.records import EventLine, event_text, wrap_hanging
from fprimepy.gds.runlog import EventFilter, RunLog
from fprimepy.gds.verbs import ALIASES, VERBS, HelpIndex

__all__ = ("HISTORY", "ConsoleState", "Outcome", "Page", "Quit", "RunSequence", "Send")

HISTORY = 10_000  # event lines kept


@dataclass
class Page:
    """A listing shown in place of the panes until Esc (or a command, a filter ...)."""

    title: str
    body: RenderableType
    scroll: int = 0  # lines from the top


@dataclass(frozen=True)
class Send:
    """What a command line asks the app to do: send ``definition`` with ``values``."""

    definition: CommandDef
    values: list[Any]


@dataclass(frozen=True)
class RunSequence:
    path: str


@dataclass(frozen=True)
class Quit:
    pass


#: what :meth:`ConsoleState.execute` makes of a line: done (``True``), refused (``False``, the
#: line stays to be corrected), or something for the app to do
Outcome = bool | Send | RunSequence | Quit

_PAGE_VERBS = ("help", "history", *KINDS)


class ConsoleState:
    """What the console shows, independent of the terminal: testable on its own.

    :meth:`execute` runs a console line: the verbs that only change what is shown happen here; a
    command to send, a sequence to run or quitting is returned for the app to do.
    """

    def __init__(self, dictionary: Dictionary, log: RunLog | None = None) -> None:
        self.dictionary = dictionary
        self.log = log
        self.lines: deque[tuple[EventRecord | None, Text]] = deque(maxlen=HISTORY)
        self.telemetry: dict[str, TlmRecord] = {}
        self.history = ChannelHistory()
        self.filter = EventFilter()
        self.scroll = 0
        self.page: Page | None = None
        self.status: RenderableType = Text(
            "Tab completes, 'help' lists the verbs and commands, PageUp scrolls back."
        )
        self.changed: Callable[[], None] = lambda: None

    # ------------------------------------------------------------------ records
    def add_event(self, record: EventRecord) -> None:
        self.lines.append((record, event_text(record, date=False)))
        if self.log is not None:
            self.log.event(record)
        self.changed()

    def add_telemetry(self, record: TlmRecord) -> None:
        self.telemetry[record.qualified_name] = record
        self.history.add(record)
        if self.log is not None:
            self.log.telemetry(record)
        self.changed()

    def note(self, text: Text | str, style: str = "bold magenta") -> None:
        line = text if isinstance(text, Text) else Text(text, style=style)
        self.lines.append((None, line))
        self.changed()

    def visible(self, rows: int) -> list[Text]:
        """The last ``rows`` entries the filter lets through (before scrolling back ``scroll``)."""
        shown = [t for r, t in self.lines if r is None or self.filter.accepts(r)]
        end = max(0, len(shown) - self.scroll)
        return shown[max(0, end - rows) : end]

    def screen(self, rows: int, width: int) -> list[Text]:
        """The event pane's last ``rows`` lines at ``width`` columns: each entry wrapped, an
        event's continuation lines under its message (see :class:`~fprimepy.gds.records.EventLine`)."""
        shown = [(r, t) for r, t in self.lines if r is None or self.filter.accepts(r)]
        end = max(0, len(shown) - self.scroll)
        out: list[Text] = []
        while end > 0 and len(out) < rows:
            end -= 1
            record, text = shown[end]
            indent = EventLine(record).indent(width) if record is not None else 2
            out[:0] = wrap_hanging(text, width, indent)
        return out[-rows:] if rows > 0 else []

    def telemetry_pane(self) -> TelemetryPane:
        return TelemetryPane(self.telemetry, self.dictionary.channels)

    # ------------------------------------------------------------------ what is shown
    def say(self, status: RenderableType | str, style: str = "") -> None:
        self.status = Text(status, style=style) if isinstance(status, str) else status
        self.changed()

    def refuse(self, message: str) -> bool:
        self.say(message, "red")
        return False

    def show(self, title: str, body: RenderableType) -> None:
        self.page = Page(title, body)
        self.say(f"{title}: PageUp/PageDown scroll, Esc returns to the events")

    def close_page(self) -> None:
        if self.page is not None:
            self.page = None
            self.changed()

    # ------------------------------------------------------------------ the command line
    def execute(self, line: str) -> Outcome:
        """Run one console line (a verb or a command); ``False`` if it was refused."""
        line = line.strip()
        if not line:
            return True
        words = line.split()
        verb = ALIASES.get(words[0], words[0])
        if verb not in _PAGE_VERBS:
            self.close_page()
        if verb == "quit":
            return Quit()
        if verb == "help":
            if len(words) > 2:
                return self.refuse("usage: " + VERBS["help"].syntax)
            return self.help(words[1] if len(words) > 1 else None)
        if verb in KINDS:
            return self.browse(verb, words[1:])
        if verb == "history":
            return self.show_history(words[1:])
        if verb == "filter":
            return self.set_filter(words[1:])
        if verb == "clear":
            self.lines.clear()
            self.scroll = 0
            self.changed()
            return True
        if verb == "seq":
            if len(words) != 3 or words[1] != "run":
                self.explain(line, 1, "usage: " + VERBS["seq"].syntax)
                return False
            return RunSequence(words[2])
        parsed = self.parse(line)
        return False if parsed is None else Send(*parsed)

    def explain(self, line: str, col: int, message: str) -> None:
        """Show a bad command in place: the line, a caret under column ``col``, and why."""
        text = Text()
        text.append("cmd> " + line + "\n")
        text.append(" " * (col - 1 + 5) + "^ ", style="bold red")
        text.append(message, style="red")
        self.say(text)

    def parse(self, line: str) -> tuple[CommandDef, list[Any]] | None:
        """The command and values of a command line, or ``None`` (explained in the status)."""
        try:
            tokens = split_arguments(line)
        except ValueError as exc:
            self.explain(line, int(exc.args[1]) + 1, "unterminated string")
            return None
        name = tokens[0]
        try:
            definition = self.dictionary.command(name.text)
        except InputError as exc:
            message = exc.message
            if "." not in name.text:  # perhaps a verb, mistyped
                close = difflib.get_close_matches(name.text, [*VERBS, *ALIASES], n=1)
                hint = f"; did you mean {close[0]!r}?" if close else " ('help' lists them)"
                message = f"unknown verb or command {name.text!r}{hint}"
            self.explain(line, name.col, message)
            return None
        values_tokens = tokens[1:]
        if len(values_tokens) != len(definition.args):
            col = (
                values_tokens[len(definition.args)].col
                if len(values_tokens) > len(definition.args)
                else len(line.rstrip()) + 1
            )
            self.explain(
                line,
                col,
                f"takes {len(definition.args)} argument(s), got {len(values_tokens)}: "
                f"{definition.signature}",
            )
            return None
        values = []
        for arg, token in zip(definition.args, values_tokens, strict=True):
            try:
                values.append(convert_argument(arg, token.text))
            except ValueError as exc:
                self.explain(line, token.col, str(exc))
                return None
        return definition, values

    def help(self, name: str | None) -> bool:
        """``help``: the verbs and commands (a page); ``help VERB``, ``help COMMAND``: the one."""
        if name is None:
            self.show("help", HelpIndex(self.dictionary))
            return True
        verb = VERBS.get(ALIASES.get(name, name))
        if verb is not None:
            self.say(verb)
            return True
        definition = self.dictionary.commands.get(name)
        if definition is None:
            close = difflib.get_close_matches(name, [*VERBS, *self.dictionary.commands], n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            return self.refuse(f"no verb or command {name!r}{hint}")
        text = Text()
        text.append(definition.signature, style="bold")
        text.append(f"  opcode {definition.opcode:#x}, {definition.kind}")
        if definition.description:
            text.append(f"\n  {definition.description}")
        for arg in definition.args:
            text.append(f"\n  {arg.name}: {arg.type_name}")
            enum_type = arg.enum
            if enum_type is not None:
                text.append(" = " + " | ".join(m.name for m in enum_type), style="cyan")
        self.say(text)
        return True

    def browse(self, kind: str, words: list[str]) -> bool:
        """``commands|events|channels|params [PATTERN]``: the dictionary's entries, as a page."""
        if len(words) > 1:
            return self.refuse("usage: " + VERBS[kind].syntax)
        pattern = words[0] if words else None
        listing = Listing(self.dictionary, kind, pattern)
        _, rows, _ = listing.rows()
        if not rows:
            return self.refuse(f"no {kind} match {pattern!r}")
        self.show(kind if pattern is None else f"{kind} {pattern}", listing)
        return True

    def show_history(self, words: list[str]) -> bool:
        """``history``: a sparkline a channel (a page); ``history CHANNEL [N]``: one, below."""
        if not words:
            self.show("history", HistoryTable(self.history, self.dictionary.channels))
            return True
        usage = "usage: " + VERBS["history"].syntax
        if len(words) > 2:
            return self.refuse(usage)
        name = words[0]
        if name not in self.dictionary.channels and name not in self.history:
            known = sorted({*self.dictionary.channels, *self.history.names()})
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            return self.refuse(f"no channel {name!r}{hint}")
        count = None
        if len(words) == 2:
            if not words[1].isdigit() or int(words[1]) == 0:
                return self.refuse(f"{usage}: N is a number of values, not {words[1]!r}")
            count = int(words[1])
        definition = self.dictionary.channels.get(name)
        self.say(HistoryView(self.history, name, definition, count))
        return True

    def set_filter(self, words: list[str]) -> bool:
        if not words or words[0] == "clear":
            self.filter = EventFilter()
        elif words[0] == "component":
            unknown = [
                w
                for w in words[1:]
                if not any(e.startswith(w + ".") for e in self.dictionary.events)
            ]
            if unknown or len(words) < 2:
                return self.refuse(
                    f"no component {unknown[0]!r}" if unknown else "filter component NAME.."
                )
            self.filter.components = set(words[1:])
        elif words[0] == "severity" and len(words) == 2:
            level = Severity.__members__.get(words[1].upper())
            if level is None:
                return self.refuse(
                    f"no severity {words[1]!r}; one of " + ", ".join(Severity.__members__)
                )
            self.filter.severity = level
        elif words[0] == "text" and len(words) >= 2:
            self.filter.search = " ".join(words[1:])
        else:
            return self.refuse("usage: " + VERBS["filter"].syntax)
        self.scroll = 0
        self.say(f"filter: {self.filter.describe()}")
        return True
