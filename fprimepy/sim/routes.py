"""Routes on a decomposed map: from a point to a piece, through the shared faces of free pieces.

A route follows the shortest chain of adjacent pieces (:meth:`Decomposition.path`, Dijkstra over the
pieces' points) and crosses from one piece into the next through the middle of their shared face.
Pieces are convex, so every leg (a point of a piece to a point on its boundary) stays inside the
piece: the route never enters an avoided region (a no-fly zone) or an obstacle. Legs are then
shortened wherever the straight line stays inside the allowed area ("string pulling").
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence

from shapely.geometry import LineString, Point
from shapely.ops import unary_union

from fprimepy.maps import Decomposition, Piece

__all__ = ("XY", "allowed_area", "locate", "route_to")

XY = tuple[float, float]

#: how far inside the allowed area a shortcut must stay (map units)
_MARGIN = 0.5


def locate(decomposition: Decomposition, at: XY, *, avoid: Iterable[str] = ()) -> Piece | None:
    """The piece the point is in; on a face between pieces, a piece not in ``avoid`` first."""
    avoided = set(avoid)
    point = Point(at)
    found = [p for p in decomposition.pieces if p.polygon.covers(point)]
    found.sort(key=lambda p: bool(p.regions & avoided))
    return found[0] if found else None


def allowed_area(decomposition: Decomposition, avoid: Iterable[str] = ()) -> object:
    """The union of the pieces in none of the regions ``avoid`` (a shapely geometry)."""
    avoided = set(avoid)
    return unary_union([p.polygon for p in decomposition.pieces if not (p.regions & avoided)])


def route_to(
    decomposition: Decomposition, start: XY, target: str, *, avoid: Sequence[str] = ()
) -> list[XY]:
    """The waypoints from ``start`` to the point of piece ``target`` (``start`` not included).

    Raises:
        InputError: if ``target`` is not a piece, or no chain of allowed pieces leads there.
    """
    goal = decomposition.piece(target)
    here = locate(decomposition, start, avoid=avoid)
    if here is None:  # outside every piece: head straight for the goal
        return [goal.point]
    chain = decomposition.path(here.name, goal.name, avoid=avoid)
    points: list[XY] = [start]
    for a, b in itertools.pairwise(chain):
        face = decomposition.face(a, b)
        middle = face.interpolate(0.5, normalized=True)
        points.append((float(middle.x), float(middle.y)))
    points.append(goal.point)
    return _pull(points, decomposition, avoid)


def _pull(points: list[XY], decomposition: Decomposition, avoid: Sequence[str]) -> list[XY]:
    """Drop the waypoints that a straight leg inside the allowed area can skip."""
    if len(points) <= 2:
        return points[1:]
    area = allowed_area(decomposition, avoid)
    inner = area.buffer(-_MARGIN)  # type: ignore[attr-defined]
    kept = [points[0]]
    i = 0
    while i < len(points) - 1:
        j = len(points) - 1
        while j > i + 1 and not inner.covers(LineString([points[i], points[j]])):
            j -= 1
        kept.append(points[j])
        i = j
    return kept[1:]
