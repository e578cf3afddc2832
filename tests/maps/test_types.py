"""The data types: rich rendering, lookups, the public façade."""

from __future__ import annotations

import io

import pytest
from rich.console import Console
from shapely.geometry import box

import fprimepy.maps
from fprimepy.errors import InputError
from fprimepy.maps import Region, RegionMap, decompose
from tests.maps.mapkit import rect, square_map

WORLD = square_map(
    rect("a", 0, 0, 6, 10), rect("b", 4, 0, 10, 10), rect("rock", 8, 8, 10, 10, obstacle=True)
)


def render(thing: object) -> str:
    buffer = io.StringIO()
    console = Console(file=buffer, width=80, color_system=None)
    console.print(thing)
    return buffer.getvalue()


def test_region_map_renders_as_a_table() -> None:
    assert render(WORLD) == (
        "            3 regions of test             \n"
        "┏━━━━━━━━━━┳━━━━━━━━━━┳━━━━━━━┳━━━━━━━━━━┓\n"
        "┃ region   ┃ kind     ┃  area ┃ vertices ┃\n"
        "┡━━━━━━━━━━╇━━━━━━━━━━╇━━━━━━━╇━━━━━━━━━━┩\n"
        "│ boundary │ boundary │ 100.0 │        4 │\n"
        "│ a        │          │  60.0 │        4 │\n"
        "│ b        │          │  60.0 │        4 │\n"
        "│ rock     │ obstacle │   4.0 │        4 │\n"
        "└──────────┴──────────┴───────┴──────────┘\n"
    )


def test_decomposition_renders_pieces_regions_areas_and_neighbours() -> None:
    assert render(decompose(WORLD)) == (
        "           4 pieces of test            \n"
        "┏━━━━━━━┳━━━━━━━━━┳━━━━━━┳━━━━━━━━━━━━┓\n"
        "┃ piece ┃ regions ┃ area ┃ neighbours ┃\n"
        "┡━━━━━━━╇━━━━━━━━━╇━━━━━━╇━━━━━━━━━━━━┩\n"
        "│ p1    │ a       │ 40.0 │ p2         │\n"
        "│ p2    │ a, b    │ 20.0 │ p1 p3      │\n"
        "│ p3    │ b       │ 20.0 │ p2 p4      │\n"
        "│ p4    │ b       │ 16.0 │ p3         │\n"
        "└───────┴─────────┴──────┴────────────┘\n"
    )


def test_region_map_lookups() -> None:
    assert WORLD.names == ("a", "b", "rock")
    assert [r.name for r in WORLD.free_regions] == ["a", "b"]
    assert [r.name for r in WORLD.obstacles] == ["rock"]
    assert "a" in WORLD and "boundary" not in WORLD
    assert len(WORLD) == 3 and [r.name for r in WORLD] == ["a", "b", "rock"]
    assert WORLD.ordered({"b", "zz", "a"}) == ["a", "b", "zz"]


def test_duplicate_names_in_a_constructed_map_are_an_error() -> None:
    with pytest.raises(InputError, match="duplicate region name 'a'"):
        RegionMap(
            (rect("a", 0, 0, 1, 1), rect("a", 1, 1, 2, 2)), Region("boundary", box(0, 0, 3, 3))
        )


def test_regions_are_frozen_values() -> None:
    region = rect("a", 0, 0, 1, 1)
    with pytest.raises(AttributeError):
        region.name = "b"  # type: ignore[misc]
    assert region == rect("a", 0, 0, 1, 1)
    assert region != rect("a", 0, 0, 1, 2)


def test_facade_exports_the_agreed_names() -> None:
    agreed = {
        "Region",
        "RegionMap",
        "Piece",
        "Decomposition",
        "load_map",
        "decompose",
        "as_pieces",
        "near",
        "within",
        "between",
        "render_map",
    }
    assert agreed <= set(fprimepy.maps.__all__)
    assert all(hasattr(fprimepy.maps, name) for name in fprimepy.maps.__all__)
