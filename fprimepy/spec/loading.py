"""``load_project``: a project from an LTLMoP ``.spec``, a native YAML or a GR(1) YAML file."""

from __future__ import annotations

import os
from pathlib import Path
from typing import cast

from fprimepy.errors import InputError, Location
from fprimepy.formats.ltlmop_spec import LtlmopSpec, read_spec_file
from fprimepy.spec.project import Action, Options, ParserKind, Project, SourceText
from fprimepy.spec.project_yaml import read_project_yaml

__all__ = ("load_project",)


def _from_ltlmop(spec: LtlmopSpec) -> Project:
    parser = spec.option("parser").strip().lower() or "structured"
    if parser not in ("structured", "ltl", "slurp"):
        raise InputError(
            f"unknown parser {parser!r} (expected structured, ltl or slurp)",
            Location(str(spec.path)),
        )
    disabled = tuple(n for n, on in (*spec.sensors, *spec.actions) if not on)
    return Project(
        name=spec.path.stem,
        sensors=spec.enabled_sensors,
        actions=tuple(Action(a) for a in spec.enabled_actions),
        customs=spec.customs,
        map_path=spec.region_path,
        source=SourceText(str(spec.path), spec.spec_lines),
        options=Options(
            parser=cast(ParserKind, parser),
            decompose=spec.flag("decompose"),
            convexify=spec.flag("convexify"),
            fastslow=spec.flag("fastslow"),
            region_encoding="binary" if spec.flag("use_region_bit_encoding") else "onehot",
            semantics="robotics",
        ),
        path=spec.path,
        spec_path=spec.path,
        region_mapping=spec.region_mapping,
        disabled=disabled,
    )


def load_project(path: str | os.PathLike[str]) -> Project:
    """The project in ``path``: an LTLMoP ``.spec``, a native YAML project or a GR(1) YAML file.

    Raises:
        InputError: for a missing file, an unknown format or bad content (with file and line).
    """
    file = Path(path)
    if not file.is_file():
        raise InputError("no such project file", Location(str(file)))
    suffix = file.suffix.lower()
    if suffix == ".spec":
        return _from_ltlmop(read_spec_file(file))
    if suffix in (".yaml", ".yml"):
        return read_project_yaml(file)
    raise InputError(
        f"unknown project format {file.suffix!r} (expected .spec, .yaml or .yml)",
        Location(str(file)),
    )
