"""Paths and map builders shared by the maps tests."""

from __future__ import annotations

from pathlib import Path

from shapely.geometry import Polygon, box

from fprimepy.maps import Region, RegionMap
from tests.shared import shared_glob, shared_path

CORPUS = shared_path("corpus/ltlmop")
REPO = Path(__file__).resolve().parents[2]
SPECS = REPO / "specs"

#: every LTLMoP map in the corpus
CORPUS_MAPS = shared_glob("corpus/ltlmop", "*/*.regions")


def square_map(*regions: Region, size: float = 10.0) -> RegionMap:
    """A map with the given regions inside the square boundary [0, size]^2."""
    return RegionMap(regions, Region("boundary", box(0, 0, size, size)), source="test")


def rect(
    name: str, x0: float, y0: float, x1: float, y1: float, *, obstacle: bool = False
) -> Region:
    return Region(name, box(x0, y0, x1, y1), obstacle)


def poly(name: str, *points: tuple[float, float]) -> Region:
    return Region(name, Polygon(points))
