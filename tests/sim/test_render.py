"""The pictures: strategy drawings with and without a map, photos, trajectory plots of a world."""

from __future__ import annotations

from pathlib import Path

from PIL import Image

from fprimepy.demos import SPECS
from fprimepy.logic import Automaton, AutState
from fprimepy.sim import GroundVehicle, World
from fprimepy.sim.render import render_photo, render_strategy, render_trajectories
from fprimepy.spec import compile_path

PNG = b"\x89PNG\r\n\x1a\n"


def _loop() -> Automaton:
    states = {
        0: AutState(0, {"go": False}, {"beep": False}, 0, (0, 1)),
        1: AutState(1, {"go": True}, {"beep": True}, 1, (0, 1)),
    }
    return Automaton(("go",), ("beep",), states, (0,))


def test_a_strategy_without_regions_is_drawn_as_rings_per_goal(tmp_path: Path) -> None:
    path = render_strategy(_loop(), tmp_path / "s.png", title="loop")
    assert path.read_bytes()[:8] == PNG
    with Image.open(path) as image:
        assert image.size[0] >= 700


def test_a_world_draws_its_trajectories_and_photos(tmp_path: Path) -> None:
    d = compile_path(SPECS / "rescap" / "rescap.yaml").decomposition
    assert d is not None
    world = World(d, out_dir=tmp_path)
    car = world.add(GroundVehicle("Car", d, start=d.piece("p1").point, speed=50.0))
    car.go_to_piece("p11")
    for k in range(1, 20):
        car.step(k * 0.5, 0.5)
        if k == 6:
            world.mark(3.0, "Car", "env", "senses x = 1")  # where the car is now
    assert (world.marks[0].x, world.marks[0].y) == (250.0, 225.0)
    plot = render_trajectories(world, tmp_path / "t.png", title="car")
    photo = render_photo(world, "Car", world.photo_path("Car", 9.5), t=9.5)
    assert plot.read_bytes()[:8] == PNG and photo.read_bytes()[:8] == PNG
    assert photo == tmp_path / "photos" / "Car-0009.50s.png"
    assert oct(plot.stat().st_mode & 0o777) != oct(0o600)  # readable like any file the user makes
