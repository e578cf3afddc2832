"""Locative regions: near, within, between, named as LTLMoP names them."""

from __future__ import annotations

import pytest

from fprimepy.errors import InputError
from fprimepy.maps import between, decompose, near, within
from tests.maps.mapkit import rect, square_map


def test_near_grows_the_region_by_fifty_units_and_is_named_like_ltlmop() -> None:
    world = square_map(rect("den", 100, 100, 120, 120), size=400)
    region = near(world, "den")
    assert region.name == "near$den$50"
    assert region.polygon.contains(world.region("den").polygon)
    assert region.polygon.bounds == pytest.approx((50, 50, 170, 170))
    assert region.color == tuple(255 - c for c in world.region("den").color)


def test_within_uses_its_distance_in_the_name() -> None:
    world = square_map(rect("den", 100, 100, 120, 120), size=400)
    region = within(world, world.region("den"), 40)
    assert region.name == "near$den$40"
    assert region.polygon.bounds == pytest.approx((60, 60, 160, 160))


def test_between_is_the_hull_minus_both_regions() -> None:
    world = square_map(rect("a", 0, 0, 2, 10), rect("b", 8, 0, 10, 10))
    region = between(world, "a", "b")
    assert region.name == "between$a$and$b$"
    assert region.polygon.equals(rect("gap", 2, 0, 8, 10).polygon)


def test_locative_regions_join_the_decomposition() -> None:
    world = square_map(rect("a", 0, 0, 2, 10), rect("b", 8, 0, 10, 10))
    pieces = decompose(world.with_regions(between(world, "a", "b")))
    assert pieces.region_names == ("a", "b", "between$a$and$b$")
    assert pieces.mapping["others"] == ()


def test_with_regions_replaces_a_region_of_the_same_name() -> None:
    world = square_map(rect("a", 0, 0, 2, 10))
    replaced = world.with_regions(rect("a", 0, 0, 5, 5))
    assert replaced.names == ("a",) and replaced.region("a").area == 25


def test_locatives_of_unknown_regions_suggest_names() -> None:
    world = square_map(rect("kitchen", 0, 0, 2, 10))
    with pytest.raises(InputError, match=r"unknown region 'kitchn' \(did you mean 'kitchen'\?\)"):
        near(world, "kitchn")
    with pytest.raises(InputError, match="must be positive"):
        within(world, "kitchen", 0)


def test_between_overlapping_regions_with_nothing_between_is_an_error() -> None:
    world = square_map(rect("a", 0, 0, 5, 5), rect("b", 0, 0, 5, 5))
    with pytest.raises(InputError, match="there is nothing between 'a' and 'b'"):
        between(world, "a", "b")
