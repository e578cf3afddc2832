"""Writing a decomposition as YAML or JSON: pieces, the region mapping and the adjacency."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import yaml

from fprimepy.errors import InputError, Location
from fprimepy.files import write_atomic
from fprimepy.maps.ltlmop_regions import regions_text
from fprimepy.maps.types import Decomposition

__all__ = ("DECOMPOSITION_SUFFIXES", "decomposition_to_dict", "write_decomposition")

DECOMPOSITION_SUFFIXES = (".yaml", ".yml", ".json", ".regions")


def _round(value: float) -> float:
    return round(float(value), 6)


def decomposition_to_dict(decomposition: Decomposition) -> dict[str, Any]:
    """Plain data: ``pieces`` (name, regions, point, area, polygon), ``mapping``, ``adjacency``.

    ``adjacency`` lists each piece's neighbours; ``faces`` gives each adjacent pair once with the
    length of the boundary they share.
    """
    region_map = decomposition.region_map
    pieces = []
    for piece in decomposition.pieces:
        ring = [[_round(x), _round(y)] for x, y in piece.polygon.exterior.coords[:-1]]
        pieces.append(
            {
                "name": piece.name,
                "regions": region_map.ordered(piece.regions),
                "point": [_round(piece.point[0]), _round(piece.point[1])],
                "area": _round(piece.area),
                "polygon": ring,
            }
        )
    faces = []
    names = list(decomposition.piece_names)
    for a, b, data in decomposition.adjacency.edges(data=True):
        first, second = sorted((a, b), key=names.index)
        faces.append({"a": first, "b": second, "length": _round(data["length"])})
    faces.sort(key=lambda f: (names.index(f["a"]), names.index(f["b"])))
    return {
        "source": region_map.source,
        "units": region_map.units,
        "decomposed": decomposition.decomposed,
        "pieces": pieces,
        "mapping": {key: list(value) for key, value in decomposition.mapping.items()},
        "adjacency": {name: list(decomposition.neighbours(name)) for name in names},
        "faces": faces,
    }


def check_output(path: str | os.PathLike[str]) -> Path:
    """The output path, or an :class:`InputError` when its suffix is not a supported format."""
    target = Path(path)
    if target.suffix.lower() not in DECOMPOSITION_SUFFIXES:
        known = ", ".join(DECOMPOSITION_SUFFIXES)
        raise InputError(
            f"cannot write a decomposition as '{target.suffix}' (use {known})",
            Location(str(target)),
        )
    return target


def write_decomposition(decomposition: Decomposition, path: str | os.PathLike[str]) -> Path:
    """Write the decomposition to ``path``, atomically.

    ``.yaml``/``.yml``/``.json`` get :func:`decomposition_to_dict`; ``.regions`` gets LTLMoP's
    decomposed map (pieces and Transitions) for LTLMoP's own tools.
    """
    target = check_output(path)
    suffix = target.suffix.lower()
    if suffix == ".regions":
        text = regions_text(decomposition)
    elif suffix == ".json":
        text = json.dumps(decomposition_to_dict(decomposition), indent=2) + "\n"
    else:
        data = decomposition_to_dict(decomposition)
        text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
    return write_atomic(target, text)
