"""Pictures of a map before and after decomposition."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from fprimepy.errors import InputError
from fprimepy.maps import between, decompose, load_map, render_map
from tests.maps.mapkit import CORPUS, SPECS


def test_rescap_picture_has_two_coloured_panels(tmp_path: Path) -> None:
    world = load_map(SPECS / "rescap" / "map.yaml")
    pieces = decompose(world)
    target = render_map(world, pieces, tmp_path / "rescap.png", route=pieces.path("p1", "p11"))
    assert target == tmp_path / "rescap.png"
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = imread(target)
    height, width = image.shape[:2]
    assert width > 1.5 * height > 600  # two panels side by side
    colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 50
    left, right = image[:, : width // 2], image[:, width // 2 :]
    assert left.std() > 0.05 and right.std() > 0.05
    assert list(tmp_path.iterdir()) == [target]  # no temporary file left behind


@pytest.mark.usefixtures("corpus")
def test_ltlmop_map_with_obstacles_and_locatives_renders(tmp_path: Path) -> None:
    world = load_map(CORPUS / "hideandseek" / "hideandseek.regions")
    world = world.with_regions(between(world, "Tree", "Wall"))
    target = render_map(world, None, tmp_path / "hide.png")
    assert target.stat().st_size > 20_000


def test_unknown_route_piece_is_an_error_and_writes_nothing(tmp_path: Path) -> None:
    world = load_map(SPECS / "alarm" / "map.yaml")
    with pytest.raises(InputError, match="unknown piece 'p99'"):
        render_map(world, None, tmp_path / "x.png", route=["p1", "p99"])
    assert not list(tmp_path.iterdir())
