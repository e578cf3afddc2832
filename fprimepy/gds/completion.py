"""Tab completion for the console's command line: console verbs, command names, the values of
enum and bool arguments (with the argument's name and type shown beside each candidate), and the
words the verbs take (``help`` a verb or command, ``channels`` an instance or channel, ``history``
a channel ...)."""

from __future__ import annotations

from collections.abc import Iterable

from prompt_toolkit.completion import CompleteEvent, Completer, Completion
from prompt_toolkit.document import Document

from fprimepy.core.fw import Severity
from fprimepy.gds.browser import KINDS
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.verbs import VERBS as _VERBS

__all__ = ("VERBS", "CommandCompleter")

#: each console verb with what the completion menu shows beside it
VERBS: dict[str, str] = {v.name: v.summary for v in _VERBS.values()}
_FILTER_KINDS = ("component", "severity", "text", "clear")


class CommandCompleter(Completer):
    """Completes the word under the cursor from the dictionary."""

    def __init__(self, dictionary: Dictionary) -> None:
        self.dictionary = dictionary
        self.instances = sorted(
            {c.rsplit(".", 1)[0] for c in dictionary.commands}
            | {e.rsplit(".", 1)[0] for e in dictionary.events}
            | {c.rsplit(".", 1)[0] for c in dictionary.channels}
        )

    def candidates(self, text: str) -> list[tuple[str, str]]:
        """``(completion, description)`` pairs for the last word of ``text``."""
        words = text.split()
        if not text or text[-1].isspace():
            words.append("")
        current = words[-1]
        if len(words) == 1:
            pairs = [(v, d) for v, d in VERBS.items()]
            pairs += [(c.name, c.signature) for c in self.dictionary.commands.values()]
            return sorted((p for p in pairs if p[0].startswith(current)), key=lambda p: p[0])
        head = words[0]
        index = len(words) - 2
        if head == "help" and index == 0:
            verbs = [(v, d) for v, d in VERBS.items() if v.startswith(current)]
            return verbs + [
                (c.name, c.signature)
                for c in sorted(self.dictionary.commands.values(), key=lambda c: c.name)
                if c.name.startswith(current)
            ]
        if head in KINDS and index == 0:
            names: dict[str, object] = getattr(self.dictionary, head)
            owners = sorted({n.rsplit(".", 1)[0] for n in names})
            return [(i, "instance") for i in owners if i.startswith(current)] + [
                (n, head[:-1]) for n in sorted(names) if n.startswith(current) and "." in current
            ]
        if head == "history" and index == 0:
            return [
                (c.name, "channel")
                for c in sorted(self.dictionary.channels.values(), key=lambda c: c.name)
                if c.name.startswith(current)
            ]
        if head == "filter":
            if index == 0:
                return [(k, "") for k in _FILTER_KINDS if k.startswith(current)]
            if words[1] == "component":
                return [(i, "instance") for i in self.instances if i.startswith(current)]
            if words[1] == "severity" and index == 1:
                return [
                    (s.name, "and more severe")
                    for s in Severity
                    if s.name.startswith(current.upper())
                ]
            return []
        if head == "seq" and index == 0:
            return [("run", "FILE")] if "run".startswith(current) else []
        definition = self.dictionary.commands.get(head)
        if definition is None or index >= len(definition.args):
            return []
        arg = definition.args[index]
        enum_type = arg.enum
        if enum_type is not None:
            return [
                (m.name, f"{arg.name}: {enum_type.__name__}")
                for m in enum_type
                if m.name.startswith(current) or m.name.startswith(current.upper())
            ]
        if arg.type_name == "bool":
            return [
                (v, f"{arg.name}: bool") for v in ("true", "false") if v.startswith(current.lower())
            ]
        return []

    def get_completions(
        self, document: Document, complete_event: CompleteEvent
    ) -> Iterable[Completion]:
        text = document.text_before_cursor
        words = text.split()
        current = "" if not text or text[-1].isspace() else words[-1]
        for value, meta in self.candidates(text):
            yield Completion(value, start_position=-len(current), display_meta=meta)
