"""Reading and writing automaton files: ``.aut`` (LTLMoP), ``.json`` (fprimepy) and ``.dot``."""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Literal

from fprimepy.errors import InputError
from fprimepy.files import write_atomic
from fprimepy.formats.aut import parse_aut_text, to_aut_text
from fprimepy.formats.dot import to_dot
from fprimepy.formats.strategy_bdd import from_bdd_json, is_bdd_json
from fprimepy.formats.strategy_json import from_json, to_json
from fprimepy.logic.automaton import Automaton
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.symbolic_automaton import Strategy
from fprimepy.logic.types import VarName
from fprimepy.reading import read_text

__all__ = ("AutomatonFormat", "read_automaton", "read_strategy", "spec_sensors", "write_automaton")

AutomatonFormat = Literal["aut", "json", "dot"]
_SUFFIXES: dict[str, AutomatonFormat] = {
    ".aut": "aut",
    ".json": "json",
    ".dot": "dot",
    ".gv": "dot",
}


def _render(aut: Automaton, format: AutomatonFormat) -> str:
    if format == "aut":
        return to_aut_text(aut)
    if format == "json":
        return to_json(aut)
    return to_dot(aut, name=Path(aut.meta.get("name", "strategy")).name)


def write_automaton(
    aut: Automaton, path: str | os.PathLike[str], *, format: AutomatonFormat | None = None
) -> Path:
    """Write ``aut`` to ``path`` atomically (a temporary file, then a rename) and return the path.

    ``format`` defaults to the one the suffix names (``.aut``, ``.json``, ``.dot``/``.gv``), else
    ``"aut"``.
    """
    target = Path(path)
    chosen: AutomatonFormat = format or _SUFFIXES.get(target.suffix.lower(), "aut")
    if chosen not in ("aut", "json", "dot"):
        raise InputError(f"unknown automaton format {chosen!r} (aut, json or dot)")
    return write_atomic(target, _render(aut, chosen))


_SECTION = re.compile(r"^(\w+):")


def spec_sensors(spec_text: str) -> tuple[VarName, ...]:
    """The enabled sensors of an LTLMoP ``.spec`` file (``name, 1`` lines under ``Sensors:``)."""
    sensors: list[VarName] = []
    inside = False
    for raw in spec_text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if _SECTION.match(raw.strip()) and "," not in raw.split("#", 1)[0]:
            inside = raw.strip().startswith("Sensors:")
            continue
        if raw.startswith("=") or (inside and not raw.strip()):
            inside = False
            continue
        if inside and line:
            name, _, flag = (p.strip() for p in line.partition(","))
            if flag in ("", "1"):
                sensors.append(name)
    return tuple(sensors)


def read_automaton(
    path: str | os.PathLike[str],
    *,
    env_vars: Sequence[VarName] | None = None,
    sys_vars: Sequence[VarName] | None = None,
    region_encoding: RegionEncoding | None = None,
) -> Automaton:
    """Read an ``.aut`` or ``.json`` automaton.

    For ``.aut`` files, which do not say which propositions are inputs, pass ``env_vars`` or
    ``sys_vars``; without either, the sensors of the LTLMoP ``.spec`` file of the same name beside
    the ``.aut`` are the inputs (LTLMoP's own convention), and otherwise every proposition is an
    output.

    Raises:
        InputError: if the file cannot be read or is not an automaton.
    """
    p = Path(path)
    return _automaton(p, read_text(p, what="automaton"), env_vars, sys_vars, region_encoding)


def _automaton(
    p: Path,
    text: str,
    env_vars: Sequence[VarName] | None,
    sys_vars: Sequence[VarName] | None,
    region_encoding: RegionEncoding | None,
) -> Automaton:
    """The automaton in ``text``, the contents of ``p`` (see :func:`read_automaton`)."""
    if p.suffix.lower() == ".json" or text.lstrip().startswith("{"):
        aut = from_json(text, file=str(p))
        if region_encoding is not None and aut.region_encoding is None:
            aut = Automaton(
                aut.env_vars, aut.sys_vars, aut.states, aut.initial, region_encoding, aut.meta
            )
        return aut
    if env_vars is None and sys_vars is None:
        spec = p.with_suffix(".spec")
        if spec.is_file():
            env_vars = spec_sensors(spec.read_text(encoding="utf-8", errors="replace"))
    return parse_aut_text(
        text, env_vars=env_vars, sys_vars=sys_vars, region_encoding=region_encoding, file=str(p)
    )


def read_strategy(
    path: str | os.PathLike[str],
    *,
    env_vars: Sequence[VarName] | None = None,
    sys_vars: Sequence[VarName] | None = None,
    region_encoding: RegionEncoding | None = None,
) -> Strategy:
    """Read a strategy: a symbolic one (``.bdd.json``, see :mod:`.strategy_bdd`) or an explicit
    automaton (:func:`read_automaton`, whose arguments the others are).

    Raises:
        InputError: if the file cannot be read or is not a strategy.
    """
    p = Path(path)
    text = read_text(p, what="strategy")
    if is_bdd_json(text):
        return from_bdd_json(text, file=str(p))
    return _automaton(p, text, env_vars, sys_vars, region_encoding)
