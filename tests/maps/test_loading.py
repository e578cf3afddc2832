"""Loading maps: LTLMoP .regions (JSON and legacy), native YAML and GeoJSON, and their errors."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.maps import as_pieces, decompose, load_map
from tests.maps.mapkit import CORPUS, CORPUS_MAPS, SPECS

Write = Callable[[str, str], Path]

YAML_MAP = """\
units: m
boundary: [[0, 0], [10, 0], [10, 10], [0, 10]]
regions:
  - name: a
    points: [[0, 0], [5, 0], [5, 5], [0, 5]]
    color: "#ff0000"
  - name: rock
    points: [[6, 6], [8, 6], [8, 8], [6, 8]]
    obstacle: true
  - name: ring
    points: [[0, 6], [5, 6], [5, 10], [0, 10]]
    holes: [[[1, 7], [2, 7], [2, 8], [1, 8]]]
"""


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("path", CORPUS_MAPS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_every_corpus_regions_file_loads_with_a_boundary(path: Path) -> None:
    region_map = load_map(path)
    assert region_map.boundary is not None
    assert region_map.units == "px"
    assert len(region_map.regions) >= 2
    assert all(r.polygon.is_valid and r.polygon.area > 0 for r in region_map.regions)


@pytest.mark.usefixtures("corpus")
def test_json_rect_uses_position_and_size_with_y_flipped() -> None:
    region_map = load_map(CORPUS / "lineFollower" / "linefollower.regions")
    # "r2": rect at position [386, 75] with size [298, 299] (pixels, y down)
    assert region_map.region("r2").polygon.bounds == (386.0, -374.0, 684.0, -75.0)
    assert region_map.region("r2").color == (255, 255, 0)


@pytest.mark.usefixtures("corpus")
def test_json_points_are_relative_to_position() -> None:
    region_map = load_map(CORPUS / "lineFollower" / "linefollower.regions")
    # boundary points [0,0]..[574,299] at position [110, 75]
    assert region_map.boundary is not None
    assert region_map.boundary.polygon.bounds == (110.0, -374.0, 684.0, -75.0)


@pytest.mark.usefixtures("corpus")
def test_legacy_tab_separated_regions_load() -> None:
    region_map = load_map(CORPUS / "hideandseek" / "hideandseek.regions")
    # Closet	rect	519	95	146	155	160	32	240
    closet = region_map.region("Closet")
    assert closet.polygon.bounds == (519.0, -250.0, 665.0, -95.0)
    assert closet.color == (160, 32, 240)
    # Tree	poly	873	190	113	35	...	0	0	113	0	65	35	24	35
    assert list(region_map.region("Tree").polygon.exterior.coords)[:2] == [
        (873.0, -190.0),
        (986.0, -190.0),
    ]


@pytest.mark.usefixtures("corpus")
def test_obstacles_section_marks_regions_as_obstacles() -> None:
    region_map = load_map(CORPUS / "hideandseek" / "hideandseek.regions")
    assert {r.name for r in region_map.obstacles} == {"Tree", "SchoolWall", "Danger", "Wall"}
    fire = load_map(CORPUS / "firefighting" / "floorplan.regions")
    assert {r.name for r in fire.obstacles} == {"wall1", "wall2"}


@pytest.mark.usefixtures("corpus")
def test_zero_width_spike_in_a_real_map_is_cleaned() -> None:
    # wall2 has the vertices (1, 242), (1, 241), (1, 242): a spike with no area
    wall = load_map(CORPUS / "firefighting" / "floorplan.regions").region("wall2")
    assert wall.polygon.is_valid
    assert (519.0, -561.0) not in list(wall.polygon.exterior.coords)


@pytest.mark.usefixtures("corpus")
def test_transitions_are_read_with_faces() -> None:
    region_map = load_map(CORPUS / "lineFollower" / "linefollower.regions")
    pairs = {frozenset((t.a, t.b)): t.faces for t in region_map.transitions}
    assert pairs[frozenset(("r2", "r1"))] == (((386.0, -75.0), (386.0, -374.0)),)


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("path", CORPUS_MAPS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_recorded_transitions_equal_computed_adjacency(path: Path) -> None:
    """LTLMoP's Transitions between non-obstacle regions are exactly our adjacency."""
    region_map = load_map(path)
    free = {r.name for r in region_map.free_regions}
    recorded = {frozenset((t.a, t.b)) for t in region_map.transitions if {t.a, t.b} <= free}
    computed = {frozenset(edge) for edge in as_pieces(region_map).adjacency.edges}
    assert computed == recorded


def test_native_yaml_map_loads_regions_obstacles_holes_and_colors(write: Write) -> None:
    region_map = load_map(write("m.yaml", YAML_MAP))
    assert region_map.names == ("a", "rock", "ring")
    assert region_map.region("a").color == (255, 0, 0)
    assert region_map.region("rock").obstacle
    assert len(region_map.region("ring").polygon.interiors) == 1
    assert region_map.region("ring").area == 20 - 1
    assert region_map.region("ring").line == 10


def test_geojson_map_loads(write: Write) -> None:
    text = """{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "boundary"},
       "geometry": {"type": "Polygon", "coordinates": [[[0,0],[4,0],[4,4],[0,4],[0,0]]]}},
      {"type": "Feature", "properties": {"name": "pond", "obstacle": true},
       "geometry": {"type": "Polygon", "coordinates": [[[1,1],[2,1],[2,2],[1,2],[1,1]]]}},
      {"type": "Feature", "properties": {"name": "yard", "color": [1, 2, 3]},
       "geometry": {"type": "Polygon", "coordinates": [[[0,0],[4,0],[4,1],[0,1],[0,0]]]}}
    ]}"""
    region_map = load_map(write("m.geojson", text))
    assert region_map.names == ("pond", "yard")
    assert region_map.region("pond").obstacle
    assert region_map.region("yard").color == (1, 2, 3)
    assert region_map.boundary is not None and region_map.boundary.area == 16


@pytest.mark.parametrize("mission", ["rescap", "rescar", "alarm", "landmine"])
def test_mission_maps_load(mission: str) -> None:
    region_map = load_map(SPECS / mission / "map.yaml")
    assert region_map.boundary is not None
    assert region_map.units == "m"


# --- errors -------------------------------------------------------------------------------------


def test_yaml_map_without_boundary_is_an_error(write: Write) -> None:
    path = write("m.yaml", "regions:\n  - name: a\n    points: [[0, 0], [1, 0], [1, 1]]\n")
    with pytest.raises(InputError, match="map has no boundary region") as info:
        load_map(path)
    assert info.value.location is not None and info.value.location.file == str(path)


def test_geojson_map_without_boundary_is_an_error(write: Write) -> None:
    path = write("m.geojson", '{"type": "FeatureCollection", "features": []}')
    with pytest.raises(InputError, match="map has no boundary region"):
        load_map(path)


@pytest.mark.usefixtures("corpus")
def test_decomposing_a_regions_map_without_boundary_is_an_error(write: Write) -> None:
    text = (CORPUS / "hideandseek" / "hideandseek.regions").read_text()
    text = "\n".join(line for line in text.splitlines() if not line.startswith("boundary\t"))
    region_map = load_map(write("nob.regions", text))
    assert region_map.boundary is None
    with pytest.raises(InputError, match="map has no boundary region"):
        decompose(region_map)
    assert len(as_pieces(region_map).pieces) == 6


def test_self_intersecting_polygon_names_the_region_and_line(write: Write) -> None:
    text = YAML_MAP.replace("[[0, 0], [5, 0], [5, 5], [0, 5]]", "[[0, 0], [5, 5], [5, 0], [0, 5]]")
    path = write("m.yaml", text)
    with pytest.raises(InputError) as info:
        load_map(path)
    message = str(info.value)
    assert message.startswith(f"{path}:5:13: region 'a' is not a simple polygon: Self-intersection")
    assert "points: [[0, 0], [5, 5]" in info.value.context()


@pytest.mark.usefixtures("corpus")
def test_self_intersecting_polygon_in_regions_file_names_the_line(write: Write) -> None:
    text = (CORPUS / "grocery" / "grocery.regions").read_text()
    bowtie = "office\tpoly\t149\t387\t102\t54\t255\t255\t0\t0\t0\t102\t54\t102\t0\t0\t54"
    lines = [bowtie if line.startswith("office\t") else line for line in text.splitlines()]
    path = write("bad.regions", "\n".join(lines))
    with pytest.raises(InputError, match="region 'office' is not a simple polygon") as info:
        load_map(path)
    assert info.value.location is not None
    assert info.value.location.line == lines.index(bowtie) + 1


def test_region_with_fewer_than_three_points_is_an_error(write: Write) -> None:
    text = YAML_MAP.replace("[[0, 0], [5, 0], [5, 5], [0, 5]]", "[[0, 0], [5, 0], [5, 0]]")
    with pytest.raises(InputError, match=r"m.yaml:5:13: region 'a' has fewer than 3 points \(2\)"):
        load_map(write("m.yaml", text))


def test_duplicate_region_names_are_an_error(write: Write) -> None:
    text = YAML_MAP.replace("name: rock", "name: a")
    with pytest.raises(InputError, match=r"m.yaml:7:5: duplicate region name 'a'"):
        load_map(write("m.yaml", text))


@pytest.mark.usefixtures("corpus")
def test_duplicate_region_names_in_regions_file_are_an_error(write: Write) -> None:
    text = (CORPUS / "grocery" / "grocery.regions").read_text().replace("office\tpoly", "r4\tpoly")
    with pytest.raises(InputError, match="duplicate region name 'r4'"):
        load_map(write("dup.regions", text))


def test_unknown_region_suggests_the_closest_name() -> None:
    region_map = load_map(SPECS / "rescap" / "map.yaml")
    with pytest.raises(InputError, match=r"unknown region 'lefft' \(did you mean 'left'\?\)"):
        region_map.region("lefft")


def test_unknown_key_suggests_the_closest_key(write: Write) -> None:
    text = YAML_MAP.replace("color:", "colour:")
    with pytest.raises(
        InputError,
        match=r"m.yaml:6:5: unknown key 'colour' in region 'a' \(did you mean 'color'\?\)",
    ):
        load_map(write("m.yaml", text))


@pytest.mark.usefixtures("corpus")
def test_unknown_obstacle_name_in_regions_file_is_an_error(write: Write) -> None:
    text = (CORPUS / "grocery" / "grocery.regions").read_text().replace("\nshelf1\n", "\nshelf\n")
    with pytest.raises(InputError, match="unknown obstacle region 'shelf'"):
        load_map(write("obs.regions", text))


def test_bad_point_is_an_error_with_its_line(write: Write) -> None:
    text = YAML_MAP.replace("[5, 5], [0, 5]]\n    color", '[5, "x"], [0, 5]]\n    color')
    with pytest.raises(InputError, match=r"m.yaml:5:\d+: a point of region 'a' must be"):
        load_map(write("m.yaml", text))


def test_region_named_boundary_in_yaml_is_an_error(write: Write) -> None:
    text = YAML_MAP.replace("name: rock", "name: boundary")
    with pytest.raises(
        InputError, match=r"m\.yaml:7:5: the boundary is the top-level 'boundary' key"
    ):
        load_map(write("m.yaml", text))


def test_region_names_must_be_propositions(write: Write) -> None:
    with pytest.raises(InputError, match=r"m\.yaml:4:11: region name 'a b' must be a letter"):
        load_map(write("m.yaml", YAML_MAP.replace("name: a\n", "name: a b\n")))
    with pytest.raises(InputError, match=r"m\.yaml:4: 'others' is reserved for the free space"):
        load_map(write("m.yaml", YAML_MAP.replace("name: a\n", "name: others\n")))


def test_invalid_yaml_is_an_error_with_its_line(write: Write) -> None:
    with pytest.raises(InputError, match=r"m.yaml:2:1: not valid YAML"):
        load_map(write("m.yaml", "boundary: [[0, 0]\nregions: ]\n"))


@pytest.mark.usefixtures("corpus")
def test_broken_json_regions_are_an_error_with_their_line(write: Write) -> None:
    text = (CORPUS / "lineFollower" / "linefollower.regions").read_text()
    lines = text.splitlines()
    number = next(i for i, line in enumerate(lines) if '"name": "r2"' in line)
    lines[number] = lines[number].replace('"r2",', '"r2"')
    with pytest.raises(InputError, match="Regions is not valid JSON: Expecting ','") as info:
        load_map(write("broken.regions", "\n".join(lines)))
    assert info.value.location is not None and info.value.location.line == number + 2


def test_unknown_format_and_missing_file_are_errors(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"unknown map format '.txt'"):
        load_map(tmp_path / "m.txt")
    with pytest.raises(InputError, match="no such map file"):
        load_map(tmp_path / "absent.yaml")
