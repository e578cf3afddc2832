"""Decomposing a map into non-overlapping convex pieces by a polygon overlay.

LTLMoP (``parseLP.checkOverLapping``) intersects the boundary with every include/exclude
combination of the regions, 2^n polygon operations. The overlay here is polynomial:

1. node the boundaries of all regions and the map boundary together and polygonize them into
   faces (``unary_union`` + ``polygonize``): every face lies wholly inside or outside each region;
2. classify each face by the regions that contain a point inside it (vectorised ``contains_xy``);
   drop faces outside the boundary or inside an obstacle;
3. merge touching faces with the same regions into one part per connected component (LTLMoP's
   contours), drop slivers smaller than 1e-7 of the boundary (LTLMoP's ``removeSmallRegions``);
4. split concave or holed parts into convex ones (:mod:`fprimepy.maps.convex`) and name them
   p1..pN, ordered by the regions they belong to (in map order, free space last), then from top to
   bottom and left to right.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.ops import polygonize, unary_union

from fprimepy.errors import InputError, Location
from fprimepy.maps.adjacency import adjacency_graph, map_scale
from fprimepy.maps.convex import convex_parts, is_convex
from fprimepy.maps.types import OTHERS, Decomposition, Piece, RegionMap

__all__ = ("as_pieces", "decompose")

#: parts smaller than this fraction of the boundary's area are slivers (LTLMoP's tolerance).
#: Thin but larger parts are kept: dropping them could disconnect the map.
SLIVER_AREA = 1e-7


def _inside_point(polygon: Polygon) -> tuple[float, float]:
    """The centroid when it lies inside (always, for convex pieces), else a point on the surface."""
    point = polygon.centroid
    if not polygon.contains(point):
        point = polygon.representative_point()
    return (float(point.x), float(point.y))


def _faces(region_map: RegionMap) -> dict[frozenset[str], list[Polygon]]:
    """The overlay faces inside the boundary and outside obstacles, keyed by their regions."""
    assert region_map.boundary is not None
    boundary = region_map.boundary.polygon
    lines = unary_union([boundary.boundary, *(r.polygon.boundary for r in region_map.regions)])
    faces = [f for f in polygonize(lines) if f.area > 0]
    if not faces:
        return {}
    points = shapely.point_on_surface(faces)
    xs, ys = shapely.get_x(points), shapely.get_y(points)
    keep = shapely.contains_xy(boundary, xs, ys)
    for obstacle in region_map.obstacles:
        keep &= ~shapely.contains_xy(obstacle.polygon, xs, ys)
    free = region_map.free_regions
    members = np.array([shapely.contains_xy(r.polygon, xs, ys) for r in free]).reshape(
        len(free), len(faces)
    )
    grouped: dict[frozenset[str], list[Polygon]] = defaultdict(list)
    for k in np.flatnonzero(keep).tolist():
        key = frozenset(free[i].name for i in np.flatnonzero(members[:, k]).tolist())
        grouped[key].append(faces[k])
    return grouped


def _parts(faces: list[Polygon]) -> list[Polygon]:
    merged = shapely.union_all(faces)
    parts = list(merged.geoms) if hasattr(merged, "geoms") else [merged]
    return [p for p in parts if isinstance(p, Polygon) and p.area > 0]


def _finish(region_map: RegionMap, keyed: list[tuple[frozenset[str], Polygon]]) -> Decomposition:
    """Name the pieces in their stable order and build the mapping and adjacency."""
    order = {r.name: i for i, r in enumerate(region_map.free_regions)}

    def rank(item: tuple[frozenset[str], Polygon, tuple[float, float]]) -> tuple[object, ...]:
        key, _, (x, y) = item
        indices = tuple(sorted(order[name] for name in key))
        return (not key, indices, -round(y, 6), round(x, 6))

    items = sorted(((key, poly, _inside_point(poly)) for key, poly in keyed), key=rank)
    pieces = tuple(
        Piece(f"p{n}", poly, point, key) for n, (key, poly, point) in enumerate(items, start=1)
    )
    mapping: dict[str, tuple[str, ...]] = {
        r.name: tuple(p.name for p in pieces if r.name in p.regions)
        for r in region_map.free_regions
    }
    mapping[OTHERS] = tuple(p.name for p in pieces if not p.regions)
    bounds = (
        region_map.boundary.polygon.bounds
        if region_map.boundary is not None
        else shapely.union_all([r.polygon for r in region_map.regions]).bounds
    )
    graph = adjacency_graph(pieces, map_scale(bounds))
    return Decomposition(pieces, mapping, graph, region_map)


def decompose(region_map: RegionMap, *, convexify: bool = True) -> Decomposition:
    """Split the map into non-overlapping pieces (convex ones when ``convexify``).

    Obstacles are removed, free space inside the boundary becomes ``others`` pieces. A map without
    a boundary is an :class:`InputError` ("map has no boundary region").
    """
    if region_map.boundary is None:
        raise InputError("map has no boundary region", Location(region_map.source))
    min_area = SLIVER_AREA * region_map.boundary.polygon.area
    keyed: list[tuple[frozenset[str], Polygon]] = []
    for key, faces in _faces(region_map).items():
        for part in _parts(faces):
            if part.area < min_area:
                continue
            convex = convex_parts(part) if convexify and not is_convex(part) else [part]
            keyed.extend((key, c) for c in convex if c.area >= min_area)
    return _finish(region_map, keyed)


def as_pieces(region_map: RegionMap) -> Decomposition:
    """The map without decomposition (LTLMoP's ``decompose: False``): one piece per region.

    Each non-obstacle region is a piece with its own name; ``others`` is empty. Adjacency is
    computed as for :func:`decompose`; regions that overlap without sharing boundary are not
    adjacent.
    """
    pieces = tuple(
        Piece(r.name, r.polygon, _inside_point(r.polygon), frozenset({r.name}))
        for r in region_map.free_regions
    )
    mapping: dict[str, tuple[str, ...]] = {p.name: (p.name,) for p in pieces}
    mapping[OTHERS] = ()
    shapes = [r.polygon for r in region_map.regions]
    if region_map.boundary is not None:
        shapes.append(region_map.boundary.polygon)
    scale = map_scale(shapely.union_all(shapes).bounds) if shapes else 1.0
    return Decomposition(pieces, mapping, adjacency_graph(pieces, scale), region_map, False)
