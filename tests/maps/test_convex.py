"""Convex decomposition of concave and holed polygons."""

from __future__ import annotations

import math
import random

import pytest
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

from fprimepy.maps.convex import convex_parts, is_convex


def assert_convex_partition(polygon: Polygon, parts: list[Polygon]) -> None:
    assert all(is_convex(p) for p in parts)
    assert sum(p.area for p in parts) == pytest.approx(polygon.area)
    assert unary_union(parts).symmetric_difference(polygon).area == pytest.approx(0, abs=1e-6)


def test_convex_polygon_is_its_own_part() -> None:
    square = box(0, 0, 1, 1)
    assert convex_parts(square) == [square]


def test_l_shape_splits_into_two_rectangles() -> None:
    ell = Polygon([(0, 0), (10, 0), (10, 4), (4, 4), (4, 10), (0, 10)])
    parts = convex_parts(ell)
    assert len(parts) == 2
    assert_convex_partition(ell, parts)


def test_u_shape_splits_into_three_rectangles() -> None:
    # ResCap's "up" area minus the no-fly zone: a notch in the middle of one side
    u = Polygon([(0, 0), (2, 0), (2, 1), (4, 1), (4, 0), (6, 0), (6, 3), (0, 3)])
    parts = convex_parts(u)
    assert len(parts) == 3
    # the balanced cuts go up from the notch: two side columns and the bar above the notch
    assert sorted(round(p.area, 9) for p in parts) == [4.0, 6.0, 6.0]
    assert_convex_partition(u, parts)


def test_square_ring_splits_into_four_parts() -> None:
    ring = box(0, 0, 10, 10).difference(box(4, 4, 6, 6))
    parts = convex_parts(ring)
    assert len(parts) == 4
    assert_convex_partition(ring, parts)


def test_polygon_with_two_holes_has_no_holed_parts() -> None:
    holed = box(0, 0, 20, 10).difference(box(2, 2, 5, 5)).difference(box(12, 4, 15, 8))
    parts = convex_parts(holed)
    assert all(not p.interiors for p in parts)
    assert_convex_partition(holed, parts)


def test_comb_with_r_reflex_vertices_gives_at_most_r_plus_one_parts() -> None:
    teeth = 5
    points = [(0.0, 0.0), (2.0 * teeth, 0.0)]
    for k in reversed(range(teeth)):
        points += [(2.0 * k + 2, 3.0), (2.0 * k + 1, 3.0), (2.0 * k + 1, 1.0), (2.0 * k, 1.0)]
    comb = Polygon([*points[:-1], (0.0, 3.0)])
    assert comb.is_valid
    parts = convex_parts(comb)
    reflex = 2 * (teeth - 1)
    assert len(parts) <= reflex + 1
    assert_convex_partition(comb, parts)


@pytest.mark.parametrize("seed", range(12))
def test_random_star_polygons_split_into_convex_parts(seed: int) -> None:
    rng = random.Random(seed)
    n = rng.randint(5, 14)
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
    star = Polygon(
        [(r * math.cos(a), r * math.sin(a)) for a, r in ((a, rng.uniform(1, 10)) for a in angles)]
    )
    assert star.is_valid  # vertices sorted by angle around the origin: a simple polygon
    assert_convex_partition(star, convex_parts(star))
