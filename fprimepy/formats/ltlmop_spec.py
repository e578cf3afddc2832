"""LTLMoP's ``.spec`` project file (``src/lib/project.py``, ``fileMethods.py``), read and written.

Sections open with ``====== NAME ======``; ``Key:`` lines (optionally followed by ``# comment``)
open a header whose data lines follow. Blank lines and ``#`` lines are skipped, except inside
``Spec:``, which keeps every line with its number in the file (``reference/ltlmop.md`` §2.1).
The writer puts the headers where LTLMoP does (``SETTINGS``: actions, compile options,
configuration, customs, region file, sensors; ``SPECIFICATION``: region mapping, then ``Spec``), so
reading what it wrote gives the same contents (the specification lines at their new numbers).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from fprimepy.errors import InputError, Location
from fprimepy.files import write_atomic
from fprimepy.reading import read_text

__all__ = ("LtlmopSpec", "parse_spec_text", "read_spec_file", "spec_to_text", "write_spec_file")

_SECTION = re.compile(r"^=+\s*([^=]+?)\s*=+\s*$")
_HEADER = re.compile(r"^(\w+):\s*(?:#.*)?$")

#: LTLMoP's defaults (``project.py``)
_DEFAULT_OPTIONS = {
    "convexify": "True",
    "fastslow": "False",
    "symbolic": "False",
    "decompose": "True",
    "use_region_bit_encoding": "True",
    "synthesizer": "jtlv",
    "parser": "structured",
}


@dataclass(frozen=True)
class LtlmopSpec:
    """The contents of a ``.spec`` file."""

    path: Path
    sensors: tuple[tuple[str, bool], ...]
    actions: tuple[tuple[str, bool], ...]
    customs: tuple[str, ...]
    options: dict[str, str]
    region_file: str | None
    region_mapping: dict[str, tuple[str, ...]]
    spec_lines: tuple[tuple[int, str], ...]
    config_name: str | None = None
    extra: dict[str, tuple[str, ...]] = field(default_factory=dict)

    @property
    def enabled_sensors(self) -> tuple[str, ...]:
        return tuple(n for n, on in self.sensors if on)

    @property
    def enabled_actions(self) -> tuple[str, ...]:
        return tuple(n for n, on in self.actions if on)

    @property
    def spec_text(self) -> str:
        return "\n".join(text for _, text in self.spec_lines)

    def option(self, key: str) -> str:
        return self.options.get(key, _DEFAULT_OPTIONS.get(key, ""))

    def flag(self, key: str) -> bool:
        return self.option(key).strip().lower() in ("true", "1", "yes")

    @property
    def region_path(self) -> Path | None:
        """The map file, relative to the ``.spec`` file."""
        return (self.path.parent / self.region_file) if self.region_file else None


def _proposition(text: str, number: int, file: str) -> tuple[str, bool]:
    parts = [p.strip() for p in text.split(",")]
    if len(parts) == 1:
        return parts[0], True
    if len(parts) != 2 or parts[1] not in ("0", "1"):
        raise InputError(
            "a proposition line is 'name, 1' (enabled) or 'name, 0' (disabled)",
            Location(file, number, 1),
            source_line=text,
        )
    return parts[0], parts[1] == "1"


def read_spec_file(path: str | os.PathLike[str]) -> LtlmopSpec:
    """Read an LTLMoP ``.spec`` file.

    Raises:
        InputError: if the file is missing or a line is malformed.
    """
    file = Path(path)
    return parse_spec_text(read_text(file, what="specification"), file)


def parse_spec_text(text: str, path: str | os.PathLike[str]) -> LtlmopSpec:
    """The contents of the ``.spec`` file ``path`` whose text is ``text``.

    Raises:
        InputError: if a line is malformed.
    """
    file = Path(path)
    name = str(file)
    headers: dict[str, list[tuple[int, str]]] = {}
    current: str | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip("\r\n")
        if _SECTION.match(line):
            current = None
            continue
        header = _HEADER.match(line)
        if header and (current != "Spec" or header.group(1) in ("RegionMapping",)):
            current = header.group(1)
            headers.setdefault(current, [])
            continue
        if current is None:
            continue
        if current == "Spec":
            headers[current].append((number, line))
            continue
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        headers[current].append((number, line.strip()))

    def values(key: str) -> list[tuple[int, str]]:
        return headers.get(key, [])

    sensors = tuple(_proposition(t, n, name) for n, t in values("Sensors"))
    actions = tuple(_proposition(t, n, name) for n, t in values("Actions"))
    customs = tuple(t.split(",")[0].strip() for _, t in values("Customs"))
    options: dict[str, str] = {}
    for n, t in values("CompileOptions"):
        if ":" not in t:
            raise InputError(
                "a compile option is 'key: value'", Location(name, n, 1), source_line=t
            )
        key, value = t.split(":", 1)
        options[key.strip()] = value.strip()
    mapping: dict[str, tuple[str, ...]] = {}
    for _, t in values("RegionMapping"):
        if "=" in t:
            key, value = t.split("=", 1)
            mapping[key.strip()] = tuple(p.strip() for p in value.split(",") if p.strip())
    region_file = values("RegionFile")[0][1] if values("RegionFile") else None
    config = values("CurrentConfigName")[0][1] if values("CurrentConfigName") else None
    spec_lines = list(values("Spec"))
    while spec_lines and not spec_lines[-1][1].strip():
        spec_lines.pop()
    known = {
        "Sensors",
        "Actions",
        "Customs",
        "CompileOptions",
        "RegionMapping",
        "RegionFile",
        "CurrentConfigName",
        "Spec",
    }
    extra = {k: tuple(t for _, t in v) for k, v in headers.items() if k not in known}
    return LtlmopSpec(
        path=file,
        sensors=sensors,
        actions=actions,
        customs=customs,
        options=options,
        region_file=region_file,
        region_mapping=mapping,
        spec_lines=tuple(spec_lines),
        config_name=config,
        extra=extra,
    )


_BANNER = (
    "# This is a specification definition file for the LTLMoP toolkit.",
    "# Format details are described at the beginning of each section below.",
)
_PROPOSITIONS = "(enabled = 1, disabled = 0)"


def spec_to_text(spec: LtlmopSpec) -> str:
    """The text of the ``.spec`` file of ``spec``, laid out as LTLMoP writes it."""
    out = [*_BANNER, "", "", "======== SETTINGS ========", ""]

    def block(key: str, comment: str, lines: list[str]) -> None:
        out.append(f"{key}: # {comment}" if comment else f"{key}:")
        out.extend(lines)
        out.append("")

    def flags(items: tuple[tuple[str, bool], ...]) -> list[str]:
        return [f"{name}, {int(on)}" for name, on in items]

    block(
        "Actions",
        f"List of action propositions and their state {_PROPOSITIONS}",
        flags(spec.actions),
    )
    block("CompileOptions", "", [f"{k}: {v}" for k, v in spec.options.items()])
    if spec.config_name is not None:
        block("CurrentConfigName", "", [spec.config_name])
    block("Customs", "List of custom propositions", list(spec.customs))
    region_file = [spec.region_file] if spec.region_file else []
    block("RegionFile", "Relative path of region description file", region_file)
    block(
        "Sensors",
        f"List of sensor propositions and their state {_PROPOSITIONS}",
        flags(spec.sensors),
    )
    for key, lines in spec.extra.items():
        block(key, "", list(lines))
    out += ["", "======== SPECIFICATION ========", ""]
    mapping = [f"{name} = {', '.join(pieces)}" for name, pieces in spec.region_mapping.items()]
    block(
        "RegionMapping", "Mapping between region names and their decomposed counterparts", mapping
    )
    out.append("Spec: # Specification in structured English")
    out.extend(text for _, text in spec.spec_lines)
    return "\n".join(out) + "\n"


def write_spec_file(spec: LtlmopSpec, path: str | os.PathLike[str]) -> Path:
    """Write ``spec`` as an LTLMoP ``.spec`` file (atomically); returns the path."""
    return write_atomic(path, spec_to_text(spec))
