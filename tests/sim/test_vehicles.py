"""Kinematic vehicles stepped by hand: speed, arrival, altitude."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fprimepy.maps import Decomposition
from fprimepy.sim import GroundVehicle, Quadrotor, World
from fprimepy.spec import compile_path

SPECS = Path(__file__).resolve().parents[2] / "specs"


def _rescap_map() -> Decomposition:
    d: Decomposition | None = compile_path(SPECS / "rescap" / "rescap.yaml").decomposition
    assert d is not None
    return d


MAP = _rescap_map()


async def test_a_vehicle_moves_at_its_top_speed_and_resolves_its_arrival() -> None:
    car = GroundVehicle("car", MAP, start=MAP.piece("p1").point, speed=10.0)
    car.go_to_piece("p4")  # (100, 225) -> (100, 375): 150 m, 15 s
    arrived = car.arrival()
    t = 0.0
    while not arrived.done():
        t = round(t + 0.5, 6)
        car.step(t, 0.5)
        assert t < 100
    assert t == 15.0
    assert car.position == MAP.piece("p4").point
    assert car.piece == "p4"
    gaps = [
        math.hypot(b.x - a.x, b.y - a.y) for a, b in zip(car.samples, car.samples[1:], strict=False)
    ]
    assert max(gaps) == pytest.approx(5.0)


async def test_a_quadrotor_takes_off_descends_and_climbs_at_its_climb_rate() -> None:
    drone = Quadrotor(
        "drone", MAP, start=MAP.piece("p1").point, speed=40, altitude=20, climb_rate=2.5
    )
    up = drone.take_off()
    for k in range(1, 81):
        drone.step(k * 0.1, 0.1)
    assert up.done() and drone.z == 20.0  # 20 m at 2.5 m/s: 8 s
    down = drone.set_altitude(5.0)  # 15 m down: 6 s
    for k in range(59):
        drone.step(8 + k * 0.1, 0.1)
    assert not down.done() and drone.z == pytest.approx(5.25)
    drone.step(14.0, 0.1)
    assert down.done() and drone.z == 5.0
    assert drone.set_altitude(5.0).done()  # already there


async def test_halting_stops_where_the_vehicle_is() -> None:
    car = GroundVehicle("car", MAP, start=MAP.piece("p1").point, speed=10.0)
    car.go_to_piece("p4")
    arrived = car.arrival()
    car.step(1.0, 1.0)
    car.halt()
    assert arrived.done() and car.position == (100.0, 235.0) and not car.moving


def test_a_world_names_its_vehicles_and_refuses_twins() -> None:
    world = World(MAP)
    world.add(GroundVehicle("car", MAP, start=(100.0, 225.0), speed=1.0))
    with pytest.raises(ValueError, match="already"):
        world.add(GroundVehicle("car", MAP, start=(100.0, 225.0), speed=1.0))
    with pytest.raises(KeyError, match="vehicles: car"):
        world.vehicle("drone")
    with pytest.raises(ValueError, match="speed must be positive"):
        GroundVehicle("slow", MAP, start=(0.0, 0.0), speed=0.0)
