"""The JSON form of a game, in the shape of ``corpus/gr1/*.json``.

``env_vars``, ``sys_vars``, ``env_init`` and ``sys_init`` (one formula each), and lists for the four
other parts; infix formulas (``!``, ``&``, ``|``, ``->``, ``<->``, ``name'`` for the next value).
fprimepy adds ``origins`` (where each conjunct came from, part by part), ``region_encoding`` and
``semantics``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fprimepy.logic.formula import Const, Formula, Next, Not, Var, conj, render_infix
from fprimepy.logic.game import PARTS, GR1Game, Origin
from fprimepy.spec.formulas import push_next

__all__ = ("game_to_json", "infix")


def infix(f: Formula) -> str:
    """``f`` in the corpus's infix syntax, next values as ``name'``."""

    def leaf(g: Formula, render: Callable[[Formula], str]) -> str | None:
        match g:
            case Const(value):
                return "TRUE" if value else "FALSE"
            case Var(name):
                return name
            case Next(Var(name)):
                return f"{name}'"
            case Next(arg):
                return render(push_next(Next(arg)))
        return None

    def is_atom(g: Formula) -> bool:
        return isinstance(g, Const | Var | Not) or (isinstance(g, Next) and isinstance(g.arg, Var))

    return render_infix(f, leaf, is_atom)


def _origin(o: Origin) -> dict[str, Any]:
    data: dict[str, Any] = {"kind": o.kind, "text": o.text}
    if o.file is not None:
        data["file"] = o.file
    if o.line is not None:
        data["line"] = o.line
    return data


def game_to_json(game: GR1Game, semantics: str | None = None) -> dict[str, Any]:
    """``game`` as a JSON-ready dict in the corpus shape, plus origins and the region encoding."""
    data: dict[str, Any] = {
        "name": game.name,
        "env_vars": list(game.env_vars),
        "sys_vars": list(game.sys_vars),
    }
    for part in PARTS:
        formulas = [c.formula for c in game.part(part)]
        if part.endswith("_init"):
            data[part] = infix(conj(formulas))
        else:
            data[part] = [infix(f) for f in formulas]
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
