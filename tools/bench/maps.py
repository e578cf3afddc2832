"""Benchmark: decompose a map of 100 overlapping random rectangles (fixed seed).

LTLMoP's include/exclude enumeration would need 2^100 polygon operations; the overlay is
polynomial. The last line printed is JSON:
``{"bench": "maps", "rectangles": 100, "pieces": N, "seconds": S}``.
"""

from __future__ import annotations

import json
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from shapely.geometry import box

from fprimepy.maps import Region, RegionMap, decompose

RECTANGLES = 100
SIZE = 1000.0
SEED = 20220523


def random_map(count: int, seed: int) -> RegionMap:
    rng = random.Random(seed)
    regions = []
    for k in range(count):
        w, h = rng.uniform(40, 250), rng.uniform(40, 250)
        x, y = rng.uniform(0, SIZE - w), rng.uniform(0, SIZE - h)
        regions.append(Region(f"r{k + 1}", box(x, y, x + w, y + h)))
    return RegionMap(tuple(regions), Region("boundary", box(0, 0, SIZE, SIZE)), source="random")


def enumeration_pieces(region_map: RegionMap) -> int:
    """LTLMoP's method (parseLP.checkOverLapping): boundary & included - excluded, 2^n times."""
    assert region_map.boundary is not None
    count = 0
    polygons = [r.polygon for r in region_map.regions]
    for mask in range(2 ** len(polygons)):
        piece = region_map.boundary.polygon
        for k, polygon in enumerate(polygons):
            piece = piece.intersection(polygon) if mask >> k & 1 else piece.difference(polygon)
            if piece.is_empty:
                break
        count += len(getattr(piece, "geoms", [piece])) if not piece.is_empty else 0
    return count


def baseline(count: int) -> None:
    """Overlay against LTLMoP's enumeration on a map small enough for 2^n."""
    region_map = random_map(count, SEED)
    start = time.perf_counter()
    contours = enumeration_pieces(region_map)
    enumeration = time.perf_counter() - start
    start = time.perf_counter()
    decompose(region_map, convexify=False)
    overlay = time.perf_counter() - start
    print(
        f"{count} rectangles: 2^n enumeration {enumeration:.3f} s ({contours} contours), "
        f"overlay {overlay:.3f} s, ratio {enumeration / overlay:.1f}x"
    )


def holes(count: int) -> None:
    """Free space around ``count`` small disjoint squares: the convex split of a holed part."""
    rng = random.Random(SEED)
    side = int(count**0.5)
    cell = SIZE / side
    regions = []
    for k in range(side * side):
        x = (k % side) * cell + rng.uniform(0.1, 0.4) * cell
        y = (k // side) * cell + rng.uniform(0.1, 0.4) * cell
        w = rng.uniform(0.2, 0.5) * cell
        regions.append(Region(f"r{k + 1}", box(x, y, x + w, y + w)))
    region_map = RegionMap(tuple(regions), Region("boundary", box(0, 0, SIZE, SIZE)))
    start = time.perf_counter()
    decomposition = decompose(region_map)
    seconds = time.perf_counter() - start
    others = len(decomposition.mapping["others"])
    print(f"free space around {side * side} squares: {others} convex pieces in {seconds:.2f} s")


def main() -> None:
    baseline(10)
    holes(100)
    region_map = random_map(RECTANGLES, SEED)
    start = time.perf_counter()
    decomposition = decompose(region_map)
    seconds = time.perf_counter() - start
    edges = decomposition.adjacency.number_of_edges()
    covered = sum(p.area for p in decomposition.pieces)
    expected = region_map.boundary.polygon.area if region_map.boundary else 0.0
    assert abs(covered - expected) < 1e-6 * expected, (covered, expected)
    print(f"{len(decomposition.pieces)} pieces, {edges} adjacencies in {seconds:.2f} s")
    result = {
        "bench": "maps",
        "rectangles": RECTANGLES,
        "pieces": len(decomposition.pieces),
        "seconds": round(seconds, 3),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
