"""``load_map``: read a map file of any supported format, chosen by its extension."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from fprimepy.errors import InputError, Location
from fprimepy.maps.ltlmop_regions import read_regions
from fprimepy.maps.native_format import read_geojson, read_yaml
from fprimepy.maps.types import RegionMap

__all__ = ("MAP_SUFFIXES", "load_map")

_READERS: dict[str, Callable[[Path], RegionMap]] = {
    ".regions": read_regions,
    ".yaml": read_yaml,
    ".yml": read_yaml,
    ".geojson": read_geojson,
    ".json": read_geojson,
}
MAP_SUFFIXES = tuple(_READERS)


def load_map(path: str | os.PathLike[str]) -> RegionMap:
    """The map in ``path``: LTLMoP ``.regions``, native ``.yaml``/``.yml``, ``.geojson``/``.json``.

    Bad files raise :class:`~fprimepy.errors.InputError` naming the file and, where known, the line.
    """
    file = Path(path)
    reader = _READERS.get(file.suffix.lower())
    if reader is None:
        known = ", ".join(MAP_SUFFIXES)
        raise InputError(
            f"unknown map format '{file.suffix}' (expected one of {known})", Location(str(file))
        )
    if not file.is_file():
        raise InputError("no such map file", Location(str(file)))
    return reader(file)
