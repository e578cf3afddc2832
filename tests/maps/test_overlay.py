"""Decomposition by overlay: pieces, mapping, obstacles, free space, adjacency, paths."""

from __future__ import annotations

import itertools
import random

import pytest
from shapely.affinity import rotate, translate
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

from fprimepy.errors import InputError
from fprimepy.maps import OTHERS, Decomposition, Region, as_pieces, decompose, load_map
from fprimepy.maps.convex import is_convex
from tests.maps.mapkit import SPECS, poly, rect, square_map


def assert_partition(decomposition: Decomposition, area: float) -> None:
    """Pieces are convex, pairwise interior-disjoint, and cover ``area``."""
    polygons = [p.polygon for p in decomposition.pieces]
    assert all(is_convex(p) for p in polygons)
    assert sum(p.area for p in polygons) == pytest.approx(area)
    assert unary_union(polygons).area == pytest.approx(area)
    for piece in decomposition.pieces:
        assert piece.polygon.contains(piece.polygon.centroid)
        assert piece.polygon.covers(piece.polygon.centroid)


def test_overlapping_squares_split_into_three_pieces() -> None:
    world = square_map(rect("a", 0, 0, 6, 10), rect("b", 4, 0, 10, 10))
    pieces = decompose(world)
    assert [(p.name, sorted(p.regions), p.area) for p in pieces.pieces] == [
        ("p1", ["a"], 40.0),
        ("p2", ["a", "b"], 20.0),
        ("p3", ["b"], 40.0),
    ]
    assert pieces.mapping == {"a": ("p1", "p2"), "b": ("p2", "p3"), OTHERS: ()}
    assert sorted(map(sorted, pieces.adjacency.edges)) == [["p1", "p2"], ["p2", "p3"]]
    assert_partition(pieces, 100)


def test_region_inside_another_leaves_a_holed_piece_split_convex() -> None:
    world = square_map(rect("outer", 0, 0, 10, 10), rect("inner", 4, 4, 6, 6))
    pieces = decompose(world)
    outer_only = [p.name for p in pieces.pieces if p.regions == {"outer"}]
    assert outer_only == ["p1", "p2", "p3", "p4"]  # a square ring splits into four
    assert pieces.mapping["inner"] == ("p5",)
    assert pieces.mapping["outer"] == ("p1", "p2", "p3", "p4", "p5")
    assert_partition(pieces, 100)


def test_obstacles_are_removed_from_every_piece() -> None:
    world = square_map(rect("a", 0, 0, 10, 5), rect("rock", 3, 3, 7, 7, obstacle=True))
    pieces = decompose(world)
    assert "rock" not in pieces.mapping
    rock = world.region("rock").polygon
    assert all(p.polygon.intersection(rock).area == pytest.approx(0) for p in pieces.pieces)
    assert sum(p.area for p in pieces.pieces_of("a")) == pytest.approx(50 - 8)
    assert_partition(pieces, 100 - 16)


def test_free_space_becomes_others_pieces() -> None:
    world = square_map(rect("a", 0, 0, 4, 4))
    pieces = decompose(world)
    others = pieces.pieces_of(OTHERS)
    assert others and all(not p.regions for p in others)
    assert sum(p.area for p in others) == pytest.approx(100 - 16)
    assert pieces.piece_names[-len(others) :] == tuple(p.name for p in others)  # others last
    assert_partition(pieces, 100)


def test_regions_are_clipped_to_the_boundary() -> None:
    world = square_map(rect("a", -5, -5, 5, 5), rect("b", 5, 0, 10, 10))
    pieces = decompose(world)
    assert sum(p.area for p in pieces.pieces_of("a")) == pytest.approx(25)
    assert_partition(pieces, 100)


def test_touching_at_one_point_is_not_adjacency() -> None:
    world = square_map(rect("a", 0, 0, 5, 5), rect("b", 5, 5, 10, 10), rect("c", 5, 0, 10, 5))
    pieces = decompose(world)
    a, b, c = (pieces.pieces_of(name)[0].name for name in "abc")
    assert not pieces.adjacency.has_edge(a, b)
    assert pieces.adjacency.has_edge(a, c) and pieces.adjacency.has_edge(b, c)
    assert pieces.adjacency.edges[a, c]["length"] == pytest.approx(5)
    assert pieces.face(a, c).length == pytest.approx(5)
    assert pieces.face(a, b) is None


def test_partially_shared_edge_is_adjacency() -> None:
    # b's left edge covers only part of a's right edge, with no common vertex
    world = square_map(rect("a", 0, 0, 5, 10), rect("b", 5, 2, 9, 7))
    pieces = decompose(world, convexify=False)
    a, b = pieces.pieces_of("a")[0].name, pieces.pieces_of("b")[0].name
    assert pieces.adjacency.edges[a, b]["length"] == pytest.approx(5)


def test_without_convexify_concave_pieces_stay_whole() -> None:
    ell = poly("ell", (0, 0), (10, 0), (10, 4), (4, 4), (4, 10), (0, 10))
    world = square_map(ell)
    assert len(decompose(world, convexify=False).pieces_of("ell")) == 1
    assert len(decompose(world).pieces_of("ell")) == 2


def test_names_are_stable_and_follow_map_order() -> None:
    regions = (rect("b", 4, 0, 10, 10), rect("a", 0, 0, 6, 10))
    first, second = decompose(square_map(*regions)), decompose(square_map(*regions))
    assert [(p.name, p.regions, p.polygon.wkt) for p in first.pieces] == [
        (p.name, p.regions, p.polygon.wkt) for p in second.pieces
    ]
    assert first.region_names == ("b", "a")
    assert first.mapping["b"] == ("p1", "p2")


def test_as_pieces_keeps_each_region_as_one_piece() -> None:
    world = square_map(rect("a", 0, 0, 6, 10), rect("b", 6, 0, 10, 10), rect("r", 1, 1, 2, 2))
    world = world.with_regions(rect("r", 1, 1, 2, 2, obstacle=True))
    pieces = as_pieces(world)
    assert pieces.piece_names == ("a", "b")
    assert pieces.mapping == {"a": ("a",), "b": ("b",), OTHERS: ()}
    assert not pieces.decomposed
    assert pieces.neighbours("a") == ("b",)


def test_path_follows_adjacent_pieces_by_distance() -> None:
    pieces = decompose(load_map(SPECS / "rescap" / "map.yaml"))
    left = pieces.pieces_of("left")[0].name
    right = next(p.name for p in pieces.pieces_of("right") if "nofly" not in p.regions)
    route = pieces.path(left, right)
    assert route[0] == left and route[-1] == right
    assert all(pieces.adjacency.has_edge(a, b) for a, b in itertools.pairwise(route))
    assert len(route) == 4  # straight across the middle band
    assert pieces.path(left, left) == [left]


def test_path_can_avoid_the_pieces_of_regions() -> None:
    pieces = decompose(load_map(SPECS / "rescap" / "map.yaml"))
    route = pieces.path("p1", "p11", avoid=["nofly"])
    assert route[0] == "p1" and route[-1] == "p11"
    assert all("nofly" not in pieces.piece(name).regions for name in route)
    assert len(route) > len(pieces.path("p1", "p11"))


def test_path_between_disconnected_pieces_is_an_error() -> None:
    pieces = decompose(square_map(rect("a", 0, 0, 4, 4), rect("wall", 4, 0, 6, 10, obstacle=True)))
    a = pieces.pieces_of("a")[0].name
    east = next(p.name for p in pieces.pieces if p.polygon.centroid.x > 6)
    with pytest.raises(InputError, match=f"no path from {a} to {east}"):
        pieces.path(a, east)


def test_unknown_piece_and_region_suggest_names() -> None:
    pieces = decompose(square_map(rect("alpha", 0, 0, 4, 4)))
    with pytest.raises(InputError, match=r"unknown piece 'p11' \(did you mean 'p1'\?\)"):
        pieces.piece("p11")
    with pytest.raises(InputError, match=r"unknown region 'alfa' \(did you mean 'alpha'\?\)"):
        pieces.pieces_of("alfa")


def test_locate_finds_the_piece_under_a_point() -> None:
    pieces = decompose(square_map(rect("a", 0, 0, 6, 10), rect("b", 4, 0, 10, 10)))
    assert pieces.locate(5, 5) == pieces.piece("p2")
    assert pieces.locate(11, 5) is None


# --- the thesis's maps --------------------------------------------------------------------------


def test_rescap_decomposes_into_the_thesis_twelve_pieces() -> None:
    pieces = decompose(load_map(SPECS / "rescap" / "map.yaml"))
    assert len(pieces.pieces) == 12
    counts = {name: len(pieces.mapping[name]) for name in pieces.region_names}
    # thesis table 4-1: left {p5, p6}, right {p2, p4}, up and down four each, nofly one in each
    assert counts == {"left": 2, "up": 4, "down": 4, "right": 2, "nofly": 4}
    assert pieces.mapping[OTHERS] == ()
    assert all(len(p.regions & {"left", "up", "down", "right"}) == 1 for p in pieces.pieces)
    # thesis: [](p5 -> (p5 | p6 | p11 | p12)): left's free piece touches nofly, up and down
    (home,) = [p for p in pieces.pieces_of("left") if "nofly" not in p.regions]
    touched = {frozenset(pieces.piece(n).regions) for n in pieces.neighbours(home.name)}
    assert touched == {frozenset({"left", "nofly"}), frozenset({"up"}), frozenset({"down"})}
    assert_partition(pieces, 600 * 450)


def test_rescar_world_has_the_same_pieces_as_rescap() -> None:
    """ResCap passes its piece name to ResCar, so both decompositions must agree exactly."""
    cap = decompose(load_map(SPECS / "rescap" / "map.yaml"))
    car = decompose(load_map(SPECS / "rescar" / "map.yaml"))
    assert [(p.name, p.regions, p.polygon.wkt) for p in cap.pieces] == [
        (p.name, p.regions, p.polygon.wkt) for p in car.pieces
    ]


def test_alarm_map_has_a_command_post_next_to_every_area() -> None:
    pieces = decompose(load_map(SPECS / "alarm" / "map.yaml"))
    assert all(len(pieces.mapping[name]) == 1 for name in pieces.region_names)
    (post,) = pieces.mapping["post"]
    near = {next(iter(pieces.piece(n).regions)) for n in pieces.neighbours(post)}
    assert near == {"left", "up", "down", "right"}


def test_landmine_lake_is_cut_out_and_the_depot_reaches_every_field() -> None:
    world = load_map(SPECS / "landmine" / "map.yaml")
    pieces = decompose(world)
    assert "lake" not in pieces.mapping
    lake = world.region("lake").polygon
    assert_partition(pieces, 500 * 400 - lake.area)
    (depot,) = pieces.mapping["depot"]
    for field in ("field_sw", "field_se", "field_nw", "field_ne"):
        for piece in pieces.mapping[field]:
            route = pieces.path(depot, piece)
            assert route[-1] == piece


# --- random maps --------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(6))
def test_random_overlapping_polygons_give_a_convex_partition(seed: int) -> None:
    """Rotated rectangles and triangles in general position: every float path of the overlay."""
    rng = random.Random(seed)
    regions = []
    for k in range(8):
        cx, cy = rng.uniform(10, 90), rng.uniform(10, 90)
        if k % 2:
            shape = box(-rng.uniform(5, 25), -rng.uniform(5, 25), rng.uniform(5, 25), 8)
            shape = rotate(shape, rng.uniform(0, 180), origin=(0, 0))
        else:
            shape = Polygon([(rng.uniform(-25, 25), rng.uniform(-25, 25)) for _ in range(3)])
        regions.append(Region(f"r{k}", translate(shape, cx, cy), obstacle=k == 7))
    world = square_map(*regions, size=100)
    pieces = decompose(world)
    free = world.region("r7").polygon.intersection(box(0, 0, 100, 100))
    assert_partition(pieces, 100 * 100 - free.area)
    for name in pieces.region_names:
        inside = world.region(name).polygon.intersection(box(0, 0, 100, 100)).difference(free)
        covered = sum(p.area for p in pieces.pieces_of(name))
        assert covered == pytest.approx(inside.area, abs=1e-6 * 100 * 100)


def test_free_space_around_a_hundred_regions_is_a_convex_partition() -> None:
    rng = random.Random(7)
    regions = []
    for i in range(10):
        for j in range(10):
            x, y = 100 * i + rng.uniform(10, 40), 100 * j + rng.uniform(10, 40)
            size = rng.uniform(20, 50)
            regions.append(Region(f"r{i}_{j}", box(x, y, x + size, y + size), obstacle=j == 5))
    world = square_map(*regions, size=1000)
    pieces = decompose(world)
    obstacles = sum(r.area for r in world.obstacles)
    assert_partition(pieces, 1000 * 1000 - obstacles)
    assert all(len(pieces.mapping[r.name]) == 1 for r in world.free_regions)
    free = len(pieces.mapping[OTHERS])
    assert 100 < free < 6 * 100  # a few convex pieces around each hole
