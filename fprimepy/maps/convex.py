"""Splitting a polygon (possibly concave, possibly with holes) into convex parts.

The method, in three steps:

1. *Holes.* A polygon with a hole is split by the vertical line through the hole's centroid; the
   line crosses the hole, so no part keeps it. Repeat until no part has a hole.
2. *Reflex cuts.* In a simple polygon, extend an edge that ends in a reflex vertex into the
   interior up to the first boundary point it meets and split there
   (Chazelle & Dobkin's "naive" decomposition; every cut removes at least one reflex vertex, so a
   polygon with r reflex vertices yields at most r + 1 convex parts). Cuts that end in another
   reflex vertex (removing two at once) are preferred, then the most balanced one (the largest
   smaller part), which avoids slivers.
3. *Merging.* Adjacent parts whose union is convex are merged, longest shared edge first
   (the merging step of Hertel & Mehlhorn 1983), undoing cuts that were not needed.

Rectilinear maps thus split into rectangles, as LTLMoP's MP5 does for them.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence

import shapely
from shapely.geometry import LineString, Polygon
from shapely.geometry.polygon import orient
from shapely.ops import split
from shapely.strtree import STRtree

__all__ = ("convex_parts", "is_convex")

XY = tuple[float, float]
_CONVEX_SLACK = 1e-9
_COLLINEAR = 1e-10


def is_convex(polygon: Polygon) -> bool:
    """True for a polygon without holes that equals its convex hull (up to rounding)."""
    if len(polygon.interiors):
        return False
    hull_area = polygon.convex_hull.area
    return bool(polygon.area >= hull_area * (1 - _CONVEX_SLACK))


def _cross(o: XY, a: XY, b: XY) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _ring(polygon: Polygon) -> list[XY]:
    """The exterior of ``polygon``, counter-clockwise, without the closing and collinear points."""
    coords = [(float(x), float(y)) for x, y in orient(polygon, 1.0).exterior.coords[:-1]]
    return _drop_collinear(coords)


def _drop_collinear(points: list[XY]) -> list[XY]:
    """Remove repeated vertices and vertices on a straight line (including zero-width spikes)."""
    changed = True
    while changed and len(points) > 3:
        changed = False
        for i in range(len(points)):
            before, here, after = points[i - 1], points[i], points[(i + 1) % len(points)]
            a = math.dist(before, here)
            b = math.dist(here, after)
            if a == 0 or b == 0 or abs(_cross(before, here, after)) <= _COLLINEAR * a * b:
                del points[i]
                changed = True
                break
    return points


def _without_holes(polygon: Polygon) -> list[Polygon]:
    done: list[Polygon] = []
    todo = [polygon]
    while todo:
        current = todo.pop()
        if not len(current.interiors):
            done.append(current)
            continue
        x = Polygon(current.interiors[0]).centroid.x
        _, miny, _, maxy = current.bounds
        line = LineString([(x, miny - 1.0), (x, maxy + 1.0)])
        todo.extend(g for g in split(current, line).geoms if g.area > 0)
    return done


def _ray_hit(points: Sequence[XY], i: int, direction: XY, snap: float) -> tuple[float, int, XY]:
    """The first boundary point hit by the ray from vertex i: (distance, edge index, point).

    The edge index j means the point lies on the edge from vertex j to vertex j + 1; a hit within
    ``snap`` of a vertex is moved onto the vertex and reported with that vertex as j and the
    vertex's own coordinates.
    """
    n = len(points)
    px, py = points[i]
    norm = math.hypot(*direction)
    dx, dy = direction[0] / norm, direction[1] / norm
    best: tuple[float, int, XY] | None = None
    for j in range(n):
        if j in (i, (i - 1) % n):
            continue
        a, b = points[j], points[(j + 1) % n]
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        denom = dx * ey - dy * ex
        apx, apy = a[0] - px, a[1] - py
        if abs(denom) <= _COLLINEAR * length:
            if abs(apx * dy - apy * dx) > snap:
                continue
            hits = [(apx * dx + apy * dy, j, a), ((b[0] - px) * dx + (b[1] - py) * dy, j, b)]
        else:
            t = (apx * ey - apy * ex) / denom
            s = (apx * dy - apy * dx) / denom
            if s * length < -snap or (s - 1) * length > snap:
                continue
            if s * length <= snap:
                hits = [(t, j, a)]
            elif (1 - s) * length <= snap:
                hits = [(t, j, b)]
            else:
                hits = [(t, j, (px + t * dx, py + t * dy))]
        for hit in hits:
            if hit[0] > snap and (best is None or hit[0] < best[0]):
                best = hit
    if best is None:
        raise ArithmeticError("a ray from a reflex vertex left the polygon")
    return best


def _reflex(points: Sequence[XY], i: int) -> bool:
    before, here, after = points[i - 1], points[i], points[(i + 1) % len(points)]
    scale = math.dist(before, here) * math.dist(here, after)
    return _cross(before, here, after) < -_COLLINEAR * scale


def _cyclic(points: Sequence[XY], start: int, stop: int) -> list[XY]:
    """points[start], ..., points[stop], walking forward around the ring."""
    n = len(points)
    out = [points[start]]
    k = start
    while k != stop:
        k = (k + 1) % n
        out.append(points[k])
    return out


def _area(points: Sequence[XY]) -> float:
    """The area of a simple ring (shoelace formula)."""
    total = 0.0
    for k in range(len(points)):
        x1, y1 = points[k - 1]
        x2, y2 = points[k]
        total += x1 * y2 - x2 * y1
    return abs(total) / 2


def _best_cut(points: Sequence[XY], snap: float) -> tuple[int, int, XY] | None:
    n = len(points)
    reflex = [i for i in range(n) if _reflex(points, i)]
    best: tuple[tuple[int, float], tuple[int, int, XY]] | None = None
    for i in reflex:
        here = points[i]
        for other in (points[i - 1], points[(i + 1) % n]):
            direction = (here[0] - other[0], here[1] - other[1])
            _, j, point = _ray_hit(points, i, direction, snap)
            vertex = next((k for k in (j, (j + 1) % n) if points[k] == point), None)
            removes_two = vertex is not None and vertex in reflex
            smaller = min(_area(ring) for ring in _split_ring(list(points), i, j, point))
            rank = (0 if removes_two else 1, -smaller)
            if best is None or rank < best[0]:
                best = (rank, (i, j, point))
    return None if best is None else best[1]


def _split_ring(points: list[XY], i: int, j: int, point: XY) -> tuple[list[XY], list[XY]]:
    n = len(points)
    if point == points[j]:
        return _cyclic(points, i, j), _cyclic(points, j, i)
    if point == points[(j + 1) % n]:
        k = (j + 1) % n
        return _cyclic(points, i, k), _cyclic(points, k, i)
    first = [*_cyclic(points, i, j), point]
    second = [point, *_cyclic(points, (j + 1) % n, i)]
    return first, second


def _reflex_cuts(polygon: Polygon, snap: float) -> list[Polygon]:
    parts: list[Polygon] = []
    todo = [_ring(polygon)]
    budget = 4 * len(todo[0]) + 16
    while todo:
        points = todo.pop()
        cut = _best_cut(points, snap) if len(points) > 3 else None
        if cut is None:
            parts.append(Polygon(points))
            continue
        budget -= 1
        if budget < 0:
            raise ArithmeticError("reflex cuts did not converge")
        for ring in _split_ring(points, *cut):
            ring = _drop_collinear(ring)
            if len(ring) >= 3 and Polygon(ring).area > snap * snap:
                todo.append(ring)
    return parts


def _triangles(polygon: Polygon) -> list[Polygon]:
    """The safety net: a constrained Delaunay triangulation (always convex parts)."""
    return [t for t in shapely.constrained_delaunay_triangles(polygon).geoms if t.area > 0]


def _shared_length(a: Polygon, b: Polygon, snap: float) -> float:
    return float(a.boundary.intersection(b.boundary.buffer(snap)).length)


def _merge(parts: list[Polygon], snap: float) -> list[Polygon]:
    """Merge adjacent parts whose union is convex, longest shared boundary first.

    Candidate pairs come from a spatial index and live in a heap; a merged part gets a new id and
    its pairs with the neighbours of both halves are pushed, so each merge costs its degree.
    """
    alive: dict[int, Polygon] = dict(enumerate(parts))
    neighbours: dict[int, set[int]] = {k: set() for k in alive}
    heap: list[tuple[float, int, int]] = []

    def push(i: int, j: int) -> None:
        shared = _shared_length(alive[i], alive[j], snap)
        if shared > 4 * snap:
            neighbours[i].add(j)
            neighbours[j].add(i)
            heapq.heappush(heap, (-shared, min(i, j), max(i, j)))

    tree = STRtree(parts)
    left, right = tree.query([p.buffer(snap) for p in parts], predicate="intersects")
    for i, j in zip(left.tolist(), right.tolist(), strict=True):
        if i < j:
            push(i, j)
    next_id = len(parts)
    while heap:
        _, i, j = heapq.heappop(heap)
        if i not in alive or j not in alive:
            continue
        union = shapely.union_all([alive[i], alive[j]])
        if not (isinstance(union, Polygon) and is_convex(union)):
            continue
        k, next_id = next_id, next_id + 1
        alive[k] = Polygon(_ring(union))
        around = (neighbours.pop(i) | neighbours.pop(j)) - {i, j}
        del alive[i], alive[j]
        neighbours[k] = set()
        for n in around:
            neighbours[n] -= {i, j}
            push(k, n)
    return [alive[k] for k in sorted(alive)]


def convex_parts(polygon: Polygon, *, snap: float | None = None) -> list[Polygon]:
    """Convex polygons, without holes, whose union is ``polygon`` and whose interiors are disjoint.

    ``snap`` is the distance below which points count as equal (default: 1e-9 of the polygon's
    size).
    """
    if is_convex(polygon):
        return [polygon]
    if snap is None:
        minx, miny, maxx, maxy = polygon.bounds
        snap = 1e-9 * max(maxx - minx, maxy - miny, 1.0)
    parts: list[Polygon] = []
    for simple in _without_holes(polygon):
        try:
            parts.extend(_reflex_cuts(simple, snap))
        except ArithmeticError:
            parts.extend(_triangles(simple))
    return _merge(parts, snap)
