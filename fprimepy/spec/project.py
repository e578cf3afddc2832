"""A mission project: propositions, map, specification text and options, from any input format.

Three inputs give a :class:`Project`:

* an LTLMoP ``.spec`` file (:mod:`fprimepy.formats.ltlmop_spec`);
* the native YAML project::

      name: rescap
      sensors: [enemy, ground_casualty]
      actions:
        - attack: async_uninterruptible     # or {name: attack, kind: ...}, or just a name
        - take_photo: sync
        - attack_over                       # async_interruptible (the default)
      customs: [attack_mode]
      map: map.yaml
      specification: rescap.txt             # a file next to the project, or the text inline
      options: {parser: structured, decompose: true, region_encoding: binary}

* a GR(1) YAML file with the six parts written out (keys ``env_init`` ... ``sys_liveness``, each a
  formula or a list of formulas in infix syntax, ``x'`` or ``next(x)`` for the next value).

Every sentence keeps its line (and column) in the file it was written in.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import yaml

from fprimepy.logic.types import Semantics

__all__ = (
    "ACTION_KINDS",
    "GR1_KEYS",
    "Action",
    "ActionKind",
    "Options",
    "ParserKind",
    "Project",
    "SourceText",
    "project_to_yaml",
)

ActionKind = Literal["sync", "async_interruptible", "async_uninterruptible"]
ACTION_KINDS: tuple[ActionKind, ...] = ("sync", "async_interruptible", "async_uninterruptible")
ParserKind = Literal["structured", "ltl", "slurp", "gr1"]
GR1_KEYS = ("env_init", "sys_init", "env_safety", "sys_safety", "env_liveness", "sys_liveness")
PROJECT_KEYS = {
    "name",
    "sensors",
    "actions",
    "customs",
    "map",
    "specification",
    "options",
    "description",
    "inputs",
    "outputs",
    "env_vars",
    "sys_vars",
    *GR1_KEYS,
}
OPTION_KEYS = {
    "parser",
    "decompose",
    "convexify",
    "fastslow",
    "region_encoding",
    "semantics",
    "use_region_bit_encoding",
    "synthesizer",
    "symbolic",
}


@dataclass(frozen=True)
class Action:
    """An action proposition and how it runs (thesis table 3-1)."""

    name: str
    kind: ActionKind = "async_interruptible"


@dataclass(frozen=True)
class Options:
    """How to compile: the parser, map decomposition, region encoding, game semantics.

    ``semantics`` is how initial states are read: ``"standard"`` (for every initial input some
    initial output wins, slugs's default) or ``"robotics"`` (slugs ``--sysInitRoboticsSemantics``,
    what LTLMoP runs: every state allowed by both initial conditions must win).
    """

    parser: ParserKind = "structured"
    decompose: bool = True
    convexify: bool = True
    fastslow: bool = False
    region_encoding: Literal["binary", "onehot"] = "binary"
    semantics: Semantics = "standard"


@dataclass(frozen=True)
class SourceText:
    """Specification text as lines of a file: ``(line number, raw line)``, columns preserved."""

    file: str | None
    lines: tuple[tuple[int, str], ...]

    @property
    def text(self) -> str:
        return "\n".join(t for _, t in self.lines)

    def line(self, number: int) -> str:
        for n, t in self.lines:
            if n == number:
                return t
        return ""

    @staticmethod
    def of(text: str, file: str | None = None, first_line: int = 1) -> SourceText:
        return SourceText(file, tuple(enumerate(text.splitlines(), start=first_line)))


@dataclass(frozen=True)
class Project:
    """Everything needed to compile one robot's mission."""

    name: str
    sensors: tuple[str, ...]
    actions: tuple[Action, ...]
    customs: tuple[str, ...] = ()
    map_path: Path | None = None
    source: SourceText = field(default_factory=lambda: SourceText(None, ()))
    options: Options = field(default_factory=Options)
    path: Path | None = None
    spec_path: Path | None = None
    #: GR(1) parts written out: part -> ((formula text, line, column), ...)
    gr1: dict[str, tuple[tuple[str, int, int], ...]] | None = None
    #: LTLMoP's RegionMapping as stored in the .spec: the decomposition is recomputed, and its
    #: pieces keep these names where they agree (``fprimepy.maps.keep_numbering``)
    region_mapping: dict[str, tuple[str, ...]] = field(default_factory=dict)
    disabled: tuple[str, ...] = ()

    @property
    def action_names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.actions)

    def __rich_repr__(self) -> Iterator[Any]:
        yield self.name
        yield "sensors", self.sensors
        yield "actions", tuple(f"{a.name} ({a.kind})" for a in self.actions)
        yield "customs", self.customs, ()
        yield "map", str(self.map_path) if self.map_path else None, None
        yield "sentences", sum(1 for _, t in self.source.lines if t.strip() and t.strip()[0] != "#")
        yield "options", self.options

    @property
    def file(self) -> str | None:
        return str(self.path) if self.path is not None else None


def project_to_yaml(
    project: Project, spec_file: str | None = None, map_file: str | None = None
) -> str:
    """The native YAML form of ``project``; sentences go to ``spec_file`` if given, else inline."""
    data: dict[str, Any] = {"name": project.name}
    data["sensors"] = list(project.sensors)
    data["actions"] = [
        a.name if a.kind == "async_interruptible" else {a.name: a.kind} for a in project.actions
    ]
    data["customs"] = list(project.customs)
    if map_file is not None:
        data["map"] = map_file
    elif project.map_path is not None:
        data["map"] = str(project.map_path)
    o = project.options
    data["options"] = {
        "parser": o.parser,
        "decompose": o.decompose,
        "convexify": o.convexify,
        "fastslow": o.fastslow,
        "region_encoding": o.region_encoding,
        "semantics": o.semantics,
    }
    head = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, allow_unicode=True)
    if spec_file is not None:
        return head + yaml.safe_dump({"specification": spec_file}, sort_keys=False)
    body = project.source.text.rstrip("\n")
    lines = body.splitlines() or [""]
    return head + "specification: |\n" + "".join(f"  {line}\n" for line in lines)
