"""The console's verbs and their help: ``help VERB`` shows one, ``help`` alone lists them all.

Each :class:`Verb` knows its syntax, a one-line summary, what it does and an example or two; it
renders itself (rich), wrapped at the width it is given. :class:`HelpIndex` is what ``help`` alone
shows: every verb with its summary, then the deployment's commands.
"""

from __future__ import annotations

from dataclasses import dataclass

from rich.cells import cell_len
from rich.text import Text

from fprimepy.core.fw import Severity
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.history import HISTORY_SAMPLES
from fprimepy.gds.records import Wrapped, wrap_hanging

__all__ = ("ALIASES", "VERBS", "HelpIndex", "Verb")


@dataclass(frozen=True)
class Verb(Wrapped):
    """A console verb: how it is written, what it does, examples."""

    name: str
    syntax: str
    summary: str
    details: str
    examples: tuple[str, ...] = ()

    def lines(self, width: int) -> list[Text]:
        out = wrap_hanging(Text(self.syntax, style="bold"), width, 2)
        out += wrap_hanging(Text("  " + self.details), width, 2)
        if self.examples:
            out += wrap_hanging(Text("  examples:", style="dim"), width, 4)
            for example in self.examples:
                out += wrap_hanging(Text("    " + example, style="cyan"), width, 6)
        return out


_SEVERITIES = ", ".join(Severity.__members__)
_PATTERN = (
    "PATTERN keeps the names that contain it (in any case), or that match it as a glob when it "
    "has * ? or [..] (signalGen.*, *Count*)."
)

_ALL = (
    Verb(
        "help",
        "help [VERB | COMMAND]",
        "list the verbs and commands, or explain one",
        "Alone, lists the console's verbs and the deployment's commands. With a verb, shows how "
        "it is written, what it does and examples; with a command (instance.NAME), its "
        "arguments, their types and enum values, its opcode and what it does.",
        ("help", "help filter", "help signalGen.SignalGen_Settings"),
    ),
    Verb(
        "commands",
        "commands [PATTERN]",
        "list the commands: opcodes, kinds, arguments",
        "Lists the deployment's commands with their opcodes, kinds (sync, async, guarded) and "
        "arguments with their types. " + _PATTERN + " Esc returns to the events.",
        ("commands", "commands signalGen"),
    ),
    Verb(
        "events",
        "events [PATTERN]",
        "list the events: ids, severities, arguments",
        "Lists the events the deployment can emit with their ids, severities, arguments and "
        "formats. " + _PATTERN + " Esc returns to the events pane.",
        ("events", "events *Fault"),
    ),
    Verb(
        "channels",
        "channels [PATTERN]",
        "list the telemetry channels: ids, types, updates",
        "Lists the telemetry channels with their ids, types, update kinds (always, on change) "
        "and descriptions. " + _PATTERN + " Esc returns to the events.",
        ("channels", "channels signalGen"),
    ),
    Verb(
        "params",
        "params [PATTERN]",
        "list the parameters: ids, types, defaults",
        "Lists the parameters with their ids, types and default values. "
        + _PATTERN
        + " Esc returns to the events.",
        ("params", "params counter"),
    ),
    Verb(
        "history",
        "history [CHANNEL [N]]",
        "a channel's recent values as a sparkline",
        "Shows the last N values of CHANNEL (default: as many as fit) as a sparkline, ▁ the "
        "lowest and █ the highest, with their minimum, maximum and last value, and follows it "
        "as new values arrive. Alone, shows one sparkline for every channel that has values. "
        f"The console keeps the last {HISTORY_SAMPLES} values of each channel.",
        ("history signalGen.Output", "history counter.Count 20", "history"),
    ),
    Verb(
        "filter",
        "filter component NAME.. | severity LEVEL | text WORDS.. | clear",
        "show only some events",
        "Shows only some events in the event pane: those of the instances NAME.., those of "
        f"severity LEVEL or more severe ({_SEVERITIES}), or those whose name or text contains "
        "WORDS (in any case). A filter replaces the one of its kind and keeps the others; "
        "'filter clear' (or 'filter' alone) shows every event again. The run log keeps every "
        "event.",
        ("filter component signalGen counter", "filter severity WARNING_LO", "filter clear"),
    ),
    Verb(
        "seq",
        "seq run FILE",
        "run a command sequence",
        "Runs a sequence file: one command a line, each after a relative time (R00:00:01, "
        "R0.5: after the previous command's response) or at an absolute UTC time "
        "(2026-12-12T05:00:10Z). The file is checked against the dictionary before anything is "
        "sent; each response shows here, and the first command that fails stops the sequence.",
        ("seq run plan.seq",),
    ),
    Verb(
        "clear",
        "clear",
        "clear the event pane",
        "Empties the event pane (the run log keeps everything) and scrolls back to the newest "
        "event.",
        ("clear",),
    ),
    Verb(
        "quit",
        "quit",
        "leave the console (also exit, Ctrl-C, Ctrl-D)",
        "Leaves the console; a deployment running in this process stops, one it is attached to "
        "keeps running. The run log's folder is printed on the way out.",
        ("quit",),
    ),
)

#: every verb by name, in the order ``help`` lists them
VERBS: dict[str, Verb] = {v.name: v for v in _ALL}
#: other names of verbs
ALIASES: dict[str, str] = {"exit": "quit"}

_KEYS = (
    "Tab completes; Up/Down recall earlier lines; PageUp/PageDown scroll; Esc returns to the "
    "events."
)


class HelpIndex(Wrapped):
    """What ``help`` alone shows: the verbs with their summaries, then the commands."""

    def __init__(self, dictionary: Dictionary) -> None:
        self.dictionary = dictionary

    def lines(self, width: int) -> list[Text]:
        out = wrap_hanging(Text("verbs (help VERB for one):", style="bold"), width, 2)
        column = 2 + max(cell_len(v.syntax) for v in _ALL if len(v.syntax) <= 24) + 2
        for verb in _ALL:
            line = Text("  ")
            line.append(verb.syntax, style="cyan")
            if cell_len(verb.syntax) + 4 <= column:
                line.append(" " * (column - 2 - cell_len(verb.syntax)))
                out += wrap_hanging(line + Text(verb.summary), width, column)
            else:  # a long syntax: the summary goes under it
                out += wrap_hanging(line, width, 4)
                out += wrap_hanging(Text(" " * column + verb.summary), width, column)
        commands = sorted(self.dictionary.commands)
        heading = Text(f"commands ({len(commands)}; help COMMAND for one):", style="bold")
        out += wrap_hanging(heading, width, 2)
        out += wrap_hanging(Text("  " + ", ".join(commands)), width, 2)
        out += wrap_hanging(Text(_KEYS, style="dim"), width, 0)
        return out
