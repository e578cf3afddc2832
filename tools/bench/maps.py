"""Benchmark: decomposing maps of overlapping random rectangles, against LTLMoP's method.

    .venv/bin/python tools/bench/maps.py [--reps N] [--sizes 8,11,14] [--rectangles 100]

Maps: ``n`` random rectangles (40..250 wide and high, fixed seed) in a 1000 x 1000 boundary.
Every baseline ends with the same adjacency step as ours (``fprimepy.maps.adjacency``, shared
boundary of positive length) on its pieces, so each ratio compares the partition methods and
ours also pays for naming and the region mapping. Figures (``ratio`` = ours / baseline of the
medians over ``--reps`` interleaved repetitions; below 1 is faster):

* ``enum_n<k>_s`` for each ``k`` of ``--sizes`` (default 8, 11, 14; feasible only for small
  maps: 2^14 = 16,384 combinations take seconds, 2^16 some 15 s on a loaded machine, 2^100 never
  end): LTLMoP's ``parseLP.checkOverLapping``, every include/exclude combination of the ``k``
  regions, ``boundary & included - excluded`` with shapely, non-empty contours kept (with an
  early exit once a combination is empty, which only helps the baseline), against
  ``decompose(convexify=False)`` of the same map. The issue states no target; DESIGN says
  exponential against polynomial, so this ratio shrinks without bound as ``k`` grows and says
  little on its own: read it with the next one;
* ``refine_n<R>_s`` (``--rectangles``, default 100): the strongest simple baseline, LTLMoP's
  include/exclude split pruned to the non-empty branches (every piece so far is split by each
  region into ``piece & region`` and ``piece - region``, an untouched piece is kept), against
  ``decompose(convexify=False)``: the same contours, so the ratio is the overlay against
  refinement, with no exponential in it;
* ``convex_n<R>_s``: the same refinement, then each concave or holed contour split by shapely's
  constrained Delaunay triangulation (in C; LTLMoP's MP5 is pure Python), against
  ``decompose()`` with its convex split (fewer, larger pieces: both counts are printed);
* ``convex_holes_s``: the same pair on the free space around 100 small disjoint squares (one
  contour with 100 holes).

The last line is the JSON summary; ``rectangles``, ``pieces`` and ``seconds`` (ours, the full
decomposition of the ``--rectangles`` map) stay top-level keys, with each side's piece counts.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from harness import ROOT, Load, add_reps_argument, compare, print_summary

sys.path.insert(0, str(ROOT))

import shapely
from shapely.geometry import Polygon, box

from fprimepy.maps import Decomposition, Piece, Region, RegionMap, decompose
from fprimepy.maps.adjacency import adjacency_graph, map_scale
from fprimepy.maps.convex import is_convex

RECTANGLES = 100
SIZES = (8, 11, 14)
SIZE = 1000.0
SEED = 20220523
#: LTLMoP's removeSmallRegions and ours: parts under this fraction of the boundary are dropped
SLIVER = 1e-7


def random_map(count: int, seed: int) -> RegionMap:
    rng = random.Random(seed)
    regions = []
    for k in range(count):
        w, h = rng.uniform(40, 250), rng.uniform(40, 250)
        x, y = rng.uniform(0, SIZE - w), rng.uniform(0, SIZE - h)
        regions.append(Region(f"r{k + 1}", box(x, y, x + w, y + h)))
    return RegionMap(tuple(regions), Region("boundary", box(0, 0, SIZE, SIZE)), source="random")


def holes_map(count: int, seed: int) -> RegionMap:
    """``count`` small disjoint squares, one per cell of a grid: free space with ``count`` holes."""
    rng = random.Random(seed)
    side = int(count**0.5)
    cell = SIZE / side
    regions = []
    for k in range(side * side):
        x = (k % side) * cell + rng.uniform(0.1, 0.4) * cell
        y = (k // side) * cell + rng.uniform(0.1, 0.4) * cell
        w = rng.uniform(0.2, 0.5) * cell
        regions.append(Region(f"r{k + 1}", box(x, y, x + w, y + w)))
    return RegionMap(tuple(regions), Region("boundary", box(0, 0, SIZE, SIZE)), source="holes")


Keyed = list[tuple[frozenset[str], Polygon]]


def _contours(geometry: shapely.Geometry, regions: frozenset[str], out: Keyed) -> None:
    parts = getattr(geometry, "geoms", [geometry])
    out.extend((regions, p) for p in parts if isinstance(p, Polygon) and p.area > 0)


def enumeration(region_map: RegionMap) -> Keyed:
    """LTLMoP's method (parseLP.checkOverLapping): boundary & included - excluded, 2^n times."""
    assert region_map.boundary is not None
    regions = region_map.regions
    contours: Keyed = []
    for mask in range(2 ** len(regions)):
        piece = region_map.boundary.polygon
        for k, region in enumerate(regions):
            if mask >> k & 1:
                piece = piece.intersection(region.polygon)
            else:
                piece = piece.difference(region.polygon)
            if piece.is_empty:
                break
        else:
            _contours(
                piece, frozenset(r.name for k, r in enumerate(regions) if mask >> k & 1), contours
            )
    return contours


def refinement(region_map: RegionMap) -> Keyed:
    """The same include/exclude split, pruned to non-empty pieces: each region splits each piece."""
    assert region_map.boundary is not None
    pieces: list[tuple[frozenset[str], shapely.Geometry]] = [
        (frozenset(), region_map.boundary.polygon)
    ]
    for region in region_map.regions:
        polygon, name = region.polygon, frozenset({region.name})
        split: list[tuple[frozenset[str], shapely.Geometry]] = []
        for regions, piece in pieces:
            if not piece.intersects(polygon):
                split.append((regions, piece))
                continue
            inside, outside = piece.intersection(polygon), piece.difference(polygon)
            if not inside.is_empty:
                split.append((regions | name, inside))
            if not outside.is_empty:
                split.append((regions, outside))
        pieces = split
    contours: Keyed = []
    for regions, piece in pieces:
        _contours(piece, regions, contours)
    return contours


def triangulated(contours: Keyed) -> Keyed:
    """Every concave or holed contour split into triangles (shapely's constrained Delaunay)."""
    out: Keyed = []
    for regions, polygon in contours:
        if is_convex(polygon):
            out.append((regions, polygon))
        else:
            _contours(shapely.constrained_delaunay_triangles(polygon), regions, out)
    return out


def finish(region_map: RegionMap, keyed: Keyed) -> int:
    """The baselines' last step: drop slivers, make pieces, the same adjacency graph as ours."""
    assert region_map.boundary is not None
    min_area = SLIVER * region_map.boundary.polygon.area
    pieces = []
    for k, (regions, polygon) in enumerate(keyed):
        if polygon.area >= min_area:
            point = polygon.representative_point()
            pieces.append(Piece(f"p{k + 1}", polygon, (point.x, point.y), regions))
    adjacency_graph(pieces, map_scale(region_map.boundary.polygon.bounds))
    return len(pieces)


class Timed:
    """A callable that times one run of ``work`` and remembers the piece counts it produced."""

    def __init__(self, work: Callable[[], int]) -> None:
        self.work = work
        self.pieces: list[int] = []

    def __call__(self) -> float:
        start = time.perf_counter()
        pieces = self.work()
        seconds = time.perf_counter() - start
        self.pieces.append(pieces)
        return seconds


def _ours(region_map: RegionMap, convexify: bool) -> Timed:
    def work() -> int:
        return len(decompose(region_map, convexify=convexify).pieces)

    return Timed(work)


def _baseline(
    region_map: RegionMap, partition: Callable[[RegionMap], Keyed], *steps: Callable[[Keyed], Keyed]
) -> Timed:
    def work() -> int:
        keyed = partition(region_map)
        for step in steps:
            keyed = step(keyed)
        return finish(region_map, keyed)

    return Timed(work)


def _check(decomposition: Decomposition) -> None:
    region_map = decomposition.region_map
    covered = sum(p.area for p in decomposition.pieces)
    expected = region_map.boundary.polygon.area if region_map.boundary else 0.0
    assert abs(covered - expected) < 1e-6 * expected, (covered, expected)


def _sizes(text: str) -> Sequence[int]:
    return tuple(int(s) for s in text.split(",") if s.strip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    add_reps_argument(parser)
    parser.add_argument(
        "--sizes",
        type=_sizes,
        default=SIZES,
        help="regions of the maps for the 2^n enumeration (default 8,11,14)",
    )
    parser.add_argument("--rectangles", type=int, default=RECTANGLES, help="of the big map")
    parser.add_argument("--holes", type=int, default=100, help="squares of the holed map")
    args = parser.parse_args()
    load_start = Load.now()
    big, holes = random_map(args.rectangles, SEED), holes_map(args.holes, SEED)
    _check(decompose(big))
    sides: dict[str, tuple[Timed, Timed]] = {}
    for k in args.sizes:
        small = random_map(k, SEED)
        sides[f"enum_n{k}_s"] = (_baseline(small, enumeration), _ours(small, False))
    r = args.rectangles
    sides[f"refine_n{r}_s"] = (_baseline(big, refinement), _ours(big, False))
    sides[f"convex_n{r}_s"] = (_baseline(big, refinement, triangulated), _ours(big, True))
    sides["convex_holes_s"] = (_baseline(holes, refinement, triangulated), _ours(holes, True))
    comparisons = compare(
        {name: ("s", base, ours) for name, (base, ours) in sides.items()},
        args.reps,
        progress=lambda line: print(line, flush=True),
    )
    pieces = {
        name: {"baseline": b.pieces[-1], "ours": o.pieces[-1]} for name, (b, o) in sides.items()
    }
    for name, count in pieces.items():
        print(f"{name}: pieces: baseline {count['baseline']}, ours {count['ours']}")
    print_summary(
        "maps",
        comparisons,
        load_start,
        args.reps,
        rectangles=r,
        pieces=pieces[f"convex_n{r}_s"]["ours"],
        seconds=round(comparisons[f"convex_n{r}_s"].ours, 3),
        piece_counts=pieces,
    )


if __name__ == "__main__":
    main()
