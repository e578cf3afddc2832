"""The result of compiling a project: the game, the decomposition, the sentence table."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rich.console import Console, ConsoleOptions, RenderResult
from rich.table import Table
from rich.text import Text

from fprimepy.logic.formula import Formula
from fprimepy.logic.game import PARTS, GR1Game, Part
from fprimepy.spec.project import Project
from fprimepy.spec.regions import Regions

__all__ = ("CompiledSpec", "SentenceInfo")


@dataclass(frozen=True)
class SentenceInfo:
    """One line of the specification and the conjuncts it became."""

    file: str | None
    line: int
    text: str
    kind: str
    conjuncts: tuple[tuple[Part, Formula], ...]


@dataclass(frozen=True)
class CompiledSpec:
    """The GR(1) game of a project, with the decomposition and the sentence table."""

    game: GR1Game
    project: Project
    decomposition: Any | None = None
    sentences: tuple[SentenceInfo, ...] = ()
    warnings: tuple[str, ...] = ()
    internal: tuple[str, ...] = ()
    #: the pieces, their encoding, region -> pieces and adjacency, as the lowering used them
    regions: Regions | None = None

    def ltl_table(self) -> Table:
        """Each sentence with the conjuncts it became (infix, ``x'`` for the next value)."""
        from fprimepy.formats.infix import to_infix as infix
        from fprimepy.spec.readable import readable

        table = Table(title=f"{self.project.name}: sentences and their LTL", show_lines=True)
        table.add_column("line", justify="right")
        table.add_column("sentence")
        table.add_column("part")
        table.add_column("formula")
        for info in self.sentences:
            if not info.conjuncts:
                table.add_row(str(info.line), Text(info.text), "-", "")
                continue
            for i, (part, formula) in enumerate(info.conjuncts):
                first = i == 0
                table.add_row(
                    str(info.line) if first else "",
                    Text(info.text) if first else "",
                    part,
                    Text(infix(readable(formula, self.regions))),
                )
        return table

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        game = self.game
        props = Table(title=f"{self.project.name}: propositions", show_edge=False)
        props.add_column("kind")
        props.add_column("names")
        props.add_row("sensors", ", ".join(self.project.sensors) or "-")
        props.add_row(
            "actions",
            ", ".join(f"{a.name} ({a.kind})" for a in self.project.actions) or "-",
        )
        props.add_row("customs", ", ".join(self.project.customs) or "-")
        if self.internal:
            props.add_row("memories", ", ".join(self.internal))
        enc = game.region_encoding
        if enc is not None:
            props.add_row("regions", ", ".join(self._region_names()) or "-")
            props.add_row("pieces", ", ".join(enc.regions))
            props.add_row(f"encoding ({enc.scheme})", ", ".join(enc.bits) or "-")
        yield props
        parts = Table(title="conjuncts per part", show_edge=False)
        parts.add_column("part")
        parts.add_column("sentences", justify="right")
        parts.add_column("generated", justify="right")
        for p in PARTS:
            user = sum(1 for c in game.part(p) if c.origin.kind == "sentence")
            parts.add_row(p, str(user), str(len(game.part(p)) - user))
        yield parts
        for w in self.warnings:
            yield Text(w)

    def _region_names(self) -> list[str]:
        if self.regions is None:
            return []
        return [r for r in self.regions.names if "$" not in r]
