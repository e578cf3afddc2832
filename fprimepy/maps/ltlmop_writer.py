"""Writing a decomposition as LTLMoP's ``<name>_decomposed.regions`` (JSON form).

LTLMoP's executor finds a piece's exits by identical faces in ``Transitions``, so shared
boundaries are first split at each other's vertices (LTLMoP's ``splitSubfaces``): every shared
face is then an edge of both pieces. Points are written clockwise in pixel orientation (y down),
relative to the bounding box's top-left ``position``, as ``regions.py::writeFile`` does.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence

from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from fprimepy.maps.adjacency import map_scale
from fprimepy.maps.types import Decomposition

__all__ = ("regions_text",)

XY = tuple[float, float]
_HEADER = (
    "# This is a region definition file for the LTLMoP toolkit.\n"
    "# Format details are described at the beginning of each section below.\n"
    "# Note that all values are separated by *tabs*.\n"
)


def _on_segment(point: XY, a: XY, b: XY, tolerance: float) -> float | None:
    """The position of ``point`` along a->b (0..1, exclusive) when it lies on the segment."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    if length2 == 0:
        return None
    t = ((point[0] - a[0]) * dx + (point[1] - a[1]) * dy) / length2
    if not 0 < t < 1:
        return None
    closest = (a[0] + t * dx, a[1] + t * dy)
    return t if math.dist(closest, point) <= tolerance else None


def _split_faces(ring: Sequence[XY], others: Sequence[XY], tolerance: float) -> list[XY]:
    """``ring`` with every point of ``others`` that lies on one of its edges inserted."""
    out: list[XY] = []
    for k, a in enumerate(ring):
        b = ring[(k + 1) % len(ring)]
        out.append(a)
        inside = []
        for point in others:
            t = _on_segment(point, a, b, tolerance)
            if (
                t is not None
                and math.dist(point, a) > tolerance
                and math.dist(point, b) > tolerance
            ):
                inside.append((t, point))
        out.extend(point for _, point in sorted(set(inside)))
    return out


def _pixel_ring(polygon: Polygon) -> list[XY]:
    """Clockwise on screen (y down) is clockwise in y-up coordinates with y negated."""
    coords = orient(polygon, -1.0).exterior.coords[:-1]
    return [(float(x), -float(y)) for x, y in coords]


def _number(value: float) -> float | int:
    rounded = round(value, 6)
    return int(rounded) if float(rounded).is_integer() else rounded


def _faces(ring: Sequence[XY]) -> set[frozenset[XY]]:
    return {frozenset((_key(ring[k]), _key(ring[(k + 1) % len(ring)]))) for k in range(len(ring))}


def _key(point: XY) -> XY:
    return (_number(point[0]), _number(point[1]))


def regions_text(decomposition: Decomposition) -> str:
    """The text of a decomposed ``.regions`` file: pieces p1..pN and their shared faces."""
    region_map = decomposition.region_map
    colors = {r.name: r.color for r in region_map.regions}
    bounds = region_map.boundary.polygon.bounds if region_map.boundary else (0.0, 0.0, 1.0, 1.0)
    tolerance = 1e-7 * map_scale(bounds)
    rings = {p.name: _pixel_ring(p.polygon) for p in decomposition.pieces}
    graph = decomposition.adjacency
    split = {
        name: _split_faces(
            ring, [pt for other in graph.neighbors(name) for pt in rings[other]], tolerance
        )
        for name, ring in rings.items()
    }
    entries = []
    for piece in decomposition.pieces:
        ring = split[piece.name]
        left = min(x for x, _ in ring)
        top = min(y for _, y in ring)
        names = region_map.ordered(piece.regions)
        entries.append(
            {
                "name": piece.name,
                "color": list(colors[names[0]]) if names else [192, 192, 192],
                "holeList": [],
                "points": [[_number(x - left), _number(y - top)] for x, y in ring],
                "position": [_number(left), _number(top)],
                "type": "poly",
                "size": [
                    _number(max(x for x, _ in ring) - left),
                    _number(max(y for _, y in ring) - top),
                ],
            }
        )
    transitions = []
    order = list(decomposition.piece_names)
    for a, b in sorted(graph.edges, key=lambda e: sorted(order.index(n) for n in e)):
        first, second = sorted((a, b), key=order.index)
        shared = _faces(split[first]) & _faces(split[second])
        numbers = [str(v) for face in sorted(map(sorted, shared)) for pt in face for v in pt]
        if numbers:
            transitions.append("\t".join([first, second, *numbers]))
    return (
        _HEADER
        + "\nBackground: # Relative path of background image file\nNone\n"
        + "\nCalibrationPoints: # Vertices to use for map calibration: "
        + "(vertex_region_name, vertex_index)\n"
        + "\nObstacles: # Names of regions to treat as obstacles\n"
        + "\nRegions: # Stored as JSON string\n"
        + json.dumps(entries, indent=4)
        + "\n\nTransitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces "
        + "(face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)\n"
        + "".join(line + "\n" for line in transitions)
    )
