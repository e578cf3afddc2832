"""Names a person wrote: LTLMoP's own piece numbers kept, pieces named by their regions."""

from __future__ import annotations

from pathlib import Path

import pytest
from shapely.geometry import box

from fprimepy.logic import PlaceNames, region_label
from fprimepy.maps import Region, RegionMap, decompose, keep_numbering
from fprimepy.spec import compile_path
from tests.maps.test_ltlmop_corpus import ltlmop_mapping
from tests.shared import shared_glob, shared_path

CORPUS = shared_path("corpus/ltlmop")
WITH_MAPPING = [
    p
    for p in shared_glob("corpus/ltlmop", "*/*.spec")
    if not p.exists() or "RegionMapping:" in p.read_text(encoding="utf-8")
]


@pytest.mark.usefixtures("corpus")
def test_firefighting_keeps_the_piece_numbers_of_its_region_mapping() -> None:
    compiled = compile_path(CORPUS / "firefighting" / "firefighting.spec")
    assert compiled.regions is not None and compiled.decomposition is not None
    # the .spec's RegionMapping: living = p4, deck = p7, porch = p3, dining = p6, bedroom = p8,
    # kitchen = p5 (our own numbering was kitchen = p1, porch = p2, ...)
    assert dict(compiled.regions.mapping) == {
        "kitchen": ("p5",),
        "porch": ("p3",),
        "deck": ("p7",),
        "bedroom": ("p8",),
        "dining": ("p6",),
        "living": ("p4",),
        "others": (),
    }
    # the decomposition the simulator draws has the same names, and the encoding's order is ours
    assert compiled.decomposition.mapping == dict(compiled.regions.mapping)
    assert compiled.regions.pieces == ("p5", "p3", "p7", "p8", "p6", "p4")
    assert compiled.game.region_encoding is not None
    assert compiled.game.region_encoding.regions == compiled.regions.pieces


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("spec", WITH_MAPPING, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_region_ltlmop_keeps_whole_has_ltlmops_piece_name(spec: Path) -> None:
    expected = ltlmop_mapping(spec.read_text(encoding="utf-8"))
    regions = compile_path(spec).regions
    assert regions is not None
    for name, pieces in regions.mapping.items():
        theirs = expected.get(name, [])
        if len(pieces) == len(theirs) == 1:
            assert pieces == tuple(theirs), name
        # the free space: LTLMoP's names first, then numbers after LTLMoP's highest
        if name == "others" and pieces:
            shared = min(len(pieces), len(theirs))
            assert pieces[:shared] == tuple(theirs[:shared])
    names = [p for pieces in regions.mapping.values() for p in pieces]
    assert len(set(regions.pieces)) == len(regions.pieces)
    assert set(names) <= set(regions.pieces)


@pytest.mark.usefixtures("corpus")
def test_left_over_free_space_is_numbered_after_ltlmops_highest_piece() -> None:
    regions = compile_path(CORPUS / "CleanRooms" / "iRobotCreatewithpickup.spec").regions
    assert regions is not None
    # LTLMoP: others = p9, p10, p11 (and its highest piece is p11); ours has five free pieces
    assert regions.mapping["others"] == ("p9", "p10", "p11", "p12", "p13")


def _row() -> RegionMap:
    """A porch, an L-shaped hall (two convex pieces), a deck, and free space above the porch."""
    hall = box(10, 0, 20, 10).union(box(10, 10, 30, 20))
    return RegionMap(
        regions=(
            Region("porch", box(0, 0, 10, 10)),
            Region("hall", hall),
            Region("deck", box(20, 0, 30, 10)),
        ),
        boundary=Region("boundary", box(0, 0, 30, 20)),
    )


def test_keep_numbering_pairs_pieces_by_their_regions() -> None:
    pieces = decompose(_row())
    assert pieces.mapping == {
        "porch": ("p1",),
        "hall": ("p2", "p3"),
        "deck": ("p4",),
        "others": ("p5",),
    }
    renamed = keep_numbering(pieces, {"deck": ("p7",), "porch": ("p3",), "hall": ("p5",)})
    # the hall was one piece for LTLMoP: its first piece gets p5, the other one p8 (after p7);
    # LTLMoP had no free space: that piece is p9
    assert renamed.mapping == {
        "porch": ("p3",),
        "hall": ("p5", "p8"),
        "deck": ("p7",),
        "others": ("p9",),
    }
    assert renamed.piece_names == ("p3", "p5", "p8", "p7", "p9")  # the order stays
    old = {"p1": "p3", "p2": "p5", "p3": "p8", "p4": "p7", "p5": "p9"}
    assert {frozenset(e) for e in renamed.adjacency.edges} == {
        frozenset((old[a], old[b])) for a, b in pieces.adjacency.edges
    }
    assert renamed.piece("p7").polygon.equals(pieces.piece("p4").polygon)
    # a RegionMapping of another map changes nothing
    assert keep_numbering(pieces, {"kitchen": ("p9",)}) is pieces


def test_place_names_name_the_region_and_the_piece_only_when_it_matters() -> None:
    names = PlaceNames(
        {
            "porch": ("p3",),
            "left": ("p1", "p2"),
            "r1": ("p5",),
            "near$r1$50": ("p5", "p6"),
            "between$r1$and$r2$": ("p7",),
            "others": ("p8", "p9"),
        }
    )
    assert names.name("p3") == "porch"
    assert names.name("p1") == "left (p1)"
    assert names.name("p5") == "r1/near r1"
    assert names.name("p6") == "near r1"
    assert names.name("p7") == "between r1 and r2"
    assert names.name("p8") == "others (p8)"
    assert names.name("p42") == "p42"  # unknown: as it is
    assert PlaceNames({"r1": ("r1",)}).name("r1") == "r1"  # an undecomposed map
    assert names.pieces("left") == ("p1", "p2")
    assert names.pieces("between r1 and r2") == ("p7",)
    assert region_label("near$r1$30") == "within 30 of r1"


@pytest.mark.usefixtures("corpus")
def test_topology_sentences_name_the_regions() -> None:
    game = compile_path(CORPUS / "firefighting" / "firefighting.spec").game
    texts = [c.origin.text for c in game.sys_safety if c.origin.kind == "topology"]
    # was: "from p2 go to p2 or p1, p6"
    assert "from porch go to porch or kitchen, living" in texts
    assert "from living go to living or porch, bedroom, dining" in texts
