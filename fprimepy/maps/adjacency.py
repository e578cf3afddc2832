"""Which pieces are adjacent: they share a boundary of positive length.

LTLMoP (``regions.py::recalcAdjacency``) asks for identical faces and so has to split partially
overlapping collinear edges first (``splitSubfaces``). Here the shared boundary is measured
directly: the length of one piece's boundary that lies within ``tolerance`` of the other's (so
vertices that are off by rounding do not matter). Two pieces that touch at a single point share
(almost) no length and are not adjacent.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import networkx as nx
import shapely
from shapely.strtree import STRtree

from fprimepy.maps.types import Piece

__all__ = ("adjacency_graph", "map_scale")

#: tolerances relative to the size of the map
_TOLERANCE = 1e-7
_MIN_SHARED = 1e-4


def map_scale(bounds: tuple[float, float, float, float]) -> float:
    """The diagonal of a bounding box (at least 1): the unit of the relative tolerances."""
    minx, miny, maxx, maxy = bounds
    return max(math.hypot(maxx - minx, maxy - miny), 1.0)


def adjacency_graph(pieces: Sequence[Piece], scale: float) -> nx.Graph:
    """The graph over piece names with an edge for every shared boundary of positive length.

    Edge attributes: ``face`` (the shared boundary, a shapely line), ``length`` and ``weight``
    (the distance between the two pieces' points).
    """
    tolerance = _TOLERANCE * scale
    min_shared = _MIN_SHARED * scale
    graph = nx.Graph()
    for piece in pieces:
        graph.add_node(piece.name, point=piece.point, regions=piece.regions)
    if not pieces:
        return graph
    boundaries = [p.polygon.boundary for p in pieces]
    zones = shapely.buffer(boundaries, tolerance)
    tree = STRtree(boundaries)
    left, right = tree.query(zones, predicate="intersects")
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i >= j:
            continue
        near = shapely.intersection(boundaries[j], zones[i])
        if near.length <= min_shared:
            continue
        # the exact shared boundary, unless rounding hides it (then the part within tolerance)
        exact = shapely.intersection(boundaries[i], boundaries[j])
        face = exact if exact.length > min_shared else near
        a, b = pieces[i], pieces[j]
        graph.add_edge(
            a.name,
            b.name,
            face=shapely.line_merge(face) if face.geom_type == "MultiLineString" else face,
            length=float(face.length),
            weight=math.dist(a.point, b.point),
        )
    return graph
