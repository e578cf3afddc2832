"""Maps: regions, locative regions, decomposition into convex pieces, adjacency, pictures.

::

    from fprimepy.maps import load_map, decompose

    world = load_map("specs/rescap/map.yaml")      # or an LTLMoP .regions, or .geojson
    pieces = decompose(world)                      # p1..pN, mapping, adjacency
    pieces.mapping["left"]                         # ('p1', 'p2')
    pieces.path("p1", "p11")                       # shortest chain of adjacent pieces
    keep_numbering(pieces, {"left": ("p4", "p5")}) # an LTLMoP RegionMapping's piece names

``render_map`` is imported on first use: it needs matplotlib, which takes seconds to import, and
most of what loads a map never draws it.
"""

from typing import TYPE_CHECKING, Any

from fprimepy.maps.loading import MAP_SUFFIXES, load_map
from fprimepy.maps.locatives import DEFAULT_NEAR_DISTANCE, between, near, within
from fprimepy.maps.numbering import keep_numbering
from fprimepy.maps.overlay import as_pieces, decompose
from fprimepy.maps.types import OTHERS, Decomposition, Piece, Region, RegionMap, Transition

if TYPE_CHECKING:
    from fprimepy.maps.render import render_map

__all__ = (
    "DEFAULT_NEAR_DISTANCE",
    "MAP_SUFFIXES",
    "OTHERS",
    "Decomposition",
    "Piece",
    "Region",
    "RegionMap",
    "Transition",
    "as_pieces",
    "between",
    "decompose",
    "keep_numbering",
    "load_map",
    "near",
    "render_map",
    "within",
)


def __getattr__(name: str) -> Any:
    if name == "render_map":
        from fprimepy.maps.render import render_map

        return render_map
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
