"""The initial-state semantics a command uses: as given, else the project's own, else standard."""

from __future__ import annotations

from pathlib import Path

from fprimepy.logic.types import Semantics

__all__ = ("semantics_for",)


def semantics_for(given: Semantics | None, spec: str | Path | None) -> Semantics:
    if given is not None:
        return given
    if spec is not None and Path(spec).suffix.lower() in (".yaml", ".yml", ".spec"):
        from fprimepy.spec import load_project

        return load_project(Path(spec)).options.semantics
    return "standard"
