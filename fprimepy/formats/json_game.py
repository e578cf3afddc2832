"""The JSON game format, in the shape of ``corpus/gr1/*.json``, read and written.

``env_vars`` and ``sys_vars``; ``env_init`` and ``sys_init`` (one formula; a list is read too);
lists for the four other parts. Formulas are in the infix grammar of :mod:`.infix` (``!``, ``&``,
``^``, ``|``, ``->``, ``<->``, parentheses, ``TRUE``/``FALSE``, ``name'`` or ``next(...)`` for the
next value). fprimepy writes also ``name``, ``origins`` (where each conjunct came from, part by
part), ``region_encoding`` and ``semantics``; the reader takes ``name`` and leaves the rest.

A formula's errors name ``file:line:col`` in the JSON file (the column is exact unless the string
holds escapes before it).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.files import write_atomic
from fprimepy.formats.infix import parse_infix, to_infix
from fprimepy.logic.formula import conj
from fprimepy.logic.game import PARTS, Conjunct, GR1Game, Origin
from fprimepy.logic.game_checks import check_game
from fprimepy.reading import read_text

__all__ = ("game_to_json", "parse_game_json", "read_game_json", "write_game_json")

_STRING = re.compile(r'"((?:[^"\\]|\\.)*)"')

# --------------------------------------------------------------------------- writing


def _origin(o: Origin) -> dict[str, Any]:
    data: dict[str, Any] = {"kind": o.kind, "text": o.text}
    if o.file is not None:
        data["file"] = o.file
    if o.line is not None:
        data["line"] = o.line
    return data


def game_to_json(game: GR1Game, semantics: str | None = None) -> dict[str, Any]:
    """``game`` as a JSON-ready dict in the corpus shape, plus origins and the region encoding.

    The initial conditions of a side are written as one formula, their conjunction.
    """
    data: dict[str, Any] = {
        "name": game.name,
        "env_vars": list(game.env_vars),
        "sys_vars": list(game.sys_vars),
    }
    for part in PARTS:
        formulas = [c.formula for c in game.part(part)]
        if part.endswith("_init"):
            data[part] = to_infix(conj(formulas))
        else:
            data[part] = [to_infix(f) for f in formulas]
    data["origins"] = {p: [_origin(c.origin) for c in game.part(p)] for p in PARTS}
    enc = game.region_encoding
    if enc is not None:
        data["region_encoding"] = {
            "regions": list(enc.regions),
            "bits": list(enc.bits),
            "scheme": enc.scheme,
        }
    if semantics is not None:
        data["semantics"] = {"initial": semantics}
    return data


def write_game_json(
    game: GR1Game, path: str | os.PathLike[str], semantics: str | None = None
) -> Path:
    """Write ``game`` as a JSON game file (atomically); returns the path."""
    return write_atomic(path, json.dumps(game_to_json(game, semantics), indent=1) + "\n")


# --------------------------------------------------------------------------- reading


def _places(raw: str) -> dict[str, list[tuple[int, int]]]:
    """For each JSON string literal in ``raw``, where its text starts (line, column), in order."""
    places: dict[str, list[tuple[int, int]]] = {}
    for number, line in enumerate(raw.splitlines(), start=1):
        for match in _STRING.finditer(line):
            try:
                value = json.loads(match.group(0))
            except ValueError:
                continue
            if isinstance(value, str):
                places.setdefault(value, []).append((number, match.start(1) + 1))
    return places


def _strings(data: dict[str, Any], key: str, file: str) -> list[str]:
    value = data.get(key, [])
    if isinstance(value, str):
        return [value]
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return list(value)
    raise InputError(f"{key!r} must be a formula string or a list of them", Location(file))


def parse_game_json(raw: str, file: str = "<json>") -> GR1Game:
    """The game written in the JSON text ``raw``.

    Raises:
        InputError: if the text is not a JSON game or a formula is malformed.
    """
    try:
        data = json.loads(raw)
    except json.JSONDecodeError as exc:
        raise InputError(f"not JSON: {exc.msg}", Location(file, exc.lineno, exc.colno)) from exc
    except RecursionError:
        raise InputError("the JSON is nested too deeply", Location(file)) from None
    if not isinstance(data, dict):
        raise InputError("a JSON game is an object", Location(file))
    env_vars = _strings(data, "env_vars", file)
    sys_vars = _strings(data, "sys_vars", file)
    names = set(env_vars) | set(sys_vars)
    places = _places(raw)
    raw_lines = raw.splitlines()
    parts: dict[str, tuple[Conjunct, ...]] = {}
    for key in PARTS:
        conjuncts = []
        for text in _strings(data, key, file):
            candidates = places.get(text, [])
            line, column = candidates.pop(0) if candidates else (None, 1)
            formula = parse_infix(
                text,
                names,
                file=file,
                line=line,
                column=column,
                source_line=raw_lines[line - 1] if line is not None else text,
            )
            conjuncts.append(
                Conjunct(formula, Origin(kind="input", file=file, line=line, text=text))
            )
        parts[key] = tuple(conjuncts)
    name = data.get("name")
    game = GR1Game(
        env_vars=tuple(env_vars),
        sys_vars=tuple(sys_vars),
        env_init=parts["env_init"],
        sys_init=parts["sys_init"],
        env_safety=parts["env_safety"],
        sys_safety=parts["sys_safety"],
        env_liveness=parts["env_liveness"],
        sys_liveness=parts["sys_liveness"],
        name=name if isinstance(name, str) else Path(file).stem,
    )
    check_game(game)
    return game


def read_game_json(path: str | os.PathLike[str]) -> GR1Game:
    """The game in the JSON file ``path``.

    Raises:
        InputError: if the file cannot be read or is malformed.
    """
    return parse_game_json(read_text(path, what="game"), str(path))
