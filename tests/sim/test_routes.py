"""Routes through the free pieces: shortest chains, no avoided region, no obstacle."""

from __future__ import annotations

from pathlib import Path

import pytest
from shapely.geometry import LineString

from fprimepy.errors import InputError
from fprimepy.maps import Decomposition
from fprimepy.sim import locate, route_to
from fprimepy.spec import compile_path

SPECS = Path(__file__).resolve().parents[2] / "specs"


@pytest.fixture(scope="module")
def rescap_map() -> Decomposition:
    d: Decomposition | None = compile_path(SPECS / "rescap" / "rescap.yaml").decomposition
    assert d is not None
    return d


@pytest.fixture(scope="module")
def landmine_map() -> Decomposition:
    d: Decomposition | None = compile_path(SPECS / "landmine" / "landmine.yaml").decomposition
    assert d is not None
    return d


def test_a_route_around_the_no_fly_zone_never_touches_its_inside(rescap_map: Decomposition) -> None:
    nofly = rescap_map.region_map.region("nofly").polygon.buffer(-1e-6)
    for a in ("p1", "p4", "p7"):
        for b in ("p5", "p8", "p11", "p3", "p9"):
            start = rescap_map.piece(a).point
            route = route_to(rescap_map, start, b, avoid=["nofly"])
            assert route[-1] == rescap_map.piece(b).point
            assert not LineString([start, *route]).intersects(nofly), (a, b, route)


def test_without_avoiding_the_route_goes_straight_through(rescap_map: Decomposition) -> None:
    start = rescap_map.piece("p1").point
    assert route_to(rescap_map, start, "p11") == [rescap_map.piece("p11").point]
    around = route_to(rescap_map, start, "p11", avoid=["nofly"])
    assert len(around) > 1


def test_a_route_to_the_piece_it_is_in_is_its_point(rescap_map: Decomposition) -> None:
    assert route_to(rescap_map, (50.0, 200.0), "p1") == [rescap_map.piece("p1").point]


def test_routes_go_around_an_obstacle(landmine_map: Decomposition) -> None:
    lake = landmine_map.region_map.region("lake").polygon.buffer(-1e-6)
    start = landmine_map.piece("p2").point  # west of the lake
    route = route_to(landmine_map, start, "p5")  # east of it
    assert not LineString([start, *route]).intersects(lake)


def test_on_a_face_a_point_belongs_to_a_piece_not_avoided(rescap_map: Decomposition) -> None:
    # (200, 225) is on the face between p1 (left) and p2 (left and nofly)
    found = locate(rescap_map, (200.0, 225.0), avoid=["nofly"])
    assert found is not None and found.name == "p1"
    assert locate(rescap_map, (-5.0, -5.0)) is None


def test_an_unknown_target_piece_is_an_input_error(rescap_map: Decomposition) -> None:
    with pytest.raises(InputError, match="unknown piece 'p99'"):
        route_to(rescap_map, (100.0, 225.0), "p99")
