"""Writing LTLMoP ``_decomposed.regions`` files that LTLMoP's reader and executor accept."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.maps import as_pieces, decompose, load_map
from fprimepy.maps.export import write_decomposition
from tests.maps.mapkit import CORPUS, SPECS


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize(
    "source",
    [
        CORPUS / "firefighting" / "floorplan.regions",
        CORPUS / "hideandseek" / "hideandseek.regions",
        SPECS / "rescap" / "map.yaml",
        SPECS / "landmine" / "map.yaml",
    ],
    ids=lambda p: f"{p.parent.name}/{p.name}",
)
def test_decomposed_regions_file_round_trips(source: Path, tmp_path: Path) -> None:
    pieces = decompose(load_map(source))
    target = write_decomposition(pieces, tmp_path / "out_decomposed.regions")
    reloaded = load_map(target)
    assert reloaded.names == pieces.piece_names
    assert pieces.region_map.boundary is not None
    tolerance = 1e-8 * pieces.region_map.boundary.area  # coordinates are rounded to 1e-6
    for piece in pieces.pieces:
        written = reloaded.region(piece.name).polygon
        assert written.symmetric_difference(piece.polygon).area < tolerance
    ours = {frozenset(edge) for edge in pieces.adjacency.edges}
    # Transitions list exactly the adjacent pairs, with faces that are edges of both pieces
    assert {frozenset((t.a, t.b)) for t in reloaded.transitions} == ours
    assert {frozenset(edge) for edge in as_pieces(reloaded).adjacency.edges} == ours


def test_shared_faces_are_split_at_the_neighbours_vertices(tmp_path: Path) -> None:
    pieces = decompose(load_map(SPECS / "rescap" / "map.yaml"))
    reloaded = load_map(write_decomposition(pieces, tmp_path / "r.regions"))
    faces = {frozenset((t.a, t.b)): t.faces for t in reloaded.transitions}
    # left's nofly piece p2 [200, 300] x [150, 300] touches up's nofly piece p6 [200, 400] along
    # [200, 300] at y = 300, half of p6's lower edge: written as one face between two vertices
    assert faces[frozenset(("p2", "p6"))] == (((200.0, 300.0), (300.0, 300.0)),)
