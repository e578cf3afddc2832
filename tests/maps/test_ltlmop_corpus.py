"""Our decomposition against LTLMoP's own, as recorded in the corpus .spec files.

Each decomposed .spec records LTLMoP's ``RegionMapping`` (region -> pieces). LTLMoP's pieces
themselves are not in the corpus (only the mapping), and its MP5 convexification cuts differently,
so the number of pieces may differ. What is compared:

* the same keys: every named non-obstacle region, each locative region the spec creates
  (``between$A$and$B$``, ``near$R$D``), and ``others``;
* ``others`` is empty exactly when LTLMoP's is;
* a region LTLMoP keeps as one piece is one piece here too when it is convex;
* the pieces of each region cover exactly the region inside the boundary minus the obstacles
  (area of the union and sum of the areas, so the pieces do not overlap either).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from shapely.ops import unary_union

from fprimepy.maps import OTHERS, RegionMap, between, decompose, load_map, within
from tests.maps.mapkit import CORPUS
from tests.shared import shared_glob

DECOMPOSED_SPECS = [
    path
    for path in shared_glob("corpus/ltlmop", "*/*.spec")
    if not path.exists()  # the placeholder of an absent corpus: the tests skip (CI: fail)
    or ("RegionMapping:" in path.read_text() and "decompose: False" not in path.read_text())
]  # decompose defaults to True (LTLMoP's project.py)


def spec_section(text: str, header: str) -> list[str]:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"{header}:"))
    body = []
    for line in lines[start + 1 :]:
        if not line.strip():
            break
        body.append(line)
    return body


def ltlmop_mapping(text: str) -> dict[str, list[str]]:
    mapping = {}
    for line in spec_section(text, "RegionMapping"):
        name, _, pieces = line.partition(" = ")
        mapping[name.strip()] = [p.strip() for p in pieces.split(",") if p.strip()]
    return mapping


def with_locatives(region_map: RegionMap, names: list[str]) -> RegionMap:
    """Add the regions LTLMoP created for the spec's locative phrases."""
    extra = []
    for name in names:
        if m := re.fullmatch(r"between\$(\w+)\$and\$(\w+)\$", name):
            extra.append(between(region_map, m.group(1), m.group(2)))
        elif m := re.fullmatch(r"near\$(\w+)\$(\d+)", name):
            extra.append(within(region_map, m.group(1), float(m.group(2))))
    return region_map.with_regions(*extra)


def spec_map(spec: Path) -> tuple[RegionMap, dict[str, list[str]]]:
    text = spec.read_text()
    expected = ltlmop_mapping(text)
    (region_file,) = spec_section(text, "RegionFile")
    region_map = with_locatives(load_map(spec.parent / region_file.strip()), list(expected))
    return region_map, expected


@pytest.mark.usefixtures("corpus")
def test_the_corpus_has_decomposed_specs_with_locatives() -> None:
    names = {p.parent.name for p in DECOMPOSED_SPECS}
    assert {"grocery", "hideandseek", "DeliverMeals", "firefighting", "CleanRooms"} <= names


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("spec", DECOMPOSED_SPECS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_decomposition_agrees_with_ltlmop_region_mapping(spec: Path) -> None:
    region_map, expected = spec_map(spec)
    pieces = decompose(region_map)
    assert set(pieces.mapping) == set(expected)
    assert bool(pieces.mapping[OTHERS]) == bool(expected[OTHERS])
    assert region_map.boundary is not None
    free_space = region_map.boundary.polygon.difference(
        unary_union([r.polygon for r in region_map.obstacles])
    )
    tolerance = 1e-6 * free_space.area
    for name in pieces.region_names:
        region = region_map.region(name).polygon
        if len(expected[name]) == 1 and region.convex_hull.area == pytest.approx(region.area):
            assert len(pieces.mapping[name]) == 1, name
        polygons = [p.polygon for p in pieces.pieces_of(name)]
        inside = region.intersection(free_space).area
        assert unary_union(polygons).area == pytest.approx(inside, abs=tolerance), name
        assert sum(p.area for p in polygons) == pytest.approx(inside, abs=tolerance), name
    covered = unary_union([p.polygon for p in pieces.pieces]).area
    assert covered == pytest.approx(free_space.area, abs=tolerance)


@pytest.mark.usefixtures("corpus")
def test_grocery_between_regions_lie_between_their_shelves_rows() -> None:
    region_map, _ = spec_map(CORPUS / "grocery" / "grocery.spec")
    gap = region_map.region("between$r1$and$r2$").polygon
    r1, r2 = region_map.region("r1").polygon, region_map.region("r2").polygon
    assert gap.intersection(r1).area == pytest.approx(0, abs=1e-6)
    assert gap.intersection(r2).area == pytest.approx(0, abs=1e-6)
    hull = r1.union(r2).convex_hull
    assert gap.area == pytest.approx(hull.area - r1.area - r2.area, rel=1e-6)
