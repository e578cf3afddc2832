"""The collaboration demos (thesis examples 5-1, 4-2, 4-3), checked from real runs."""

from __future__ import annotations

import math

from shapely.geometry import LineString, Point

from fprimepy.sim import Vehicle
from tests.sim.conftest import Run, first, states


def _distance(vehicle: Vehicle, piece: str) -> list[tuple[float, float]]:
    """(t, distance to the piece's point) for every sample."""
    px, py = vehicle.decomposition.piece(piece).point
    return [(s.t, math.hypot(s.x - px, s.y - py)) for s in vehicle.samples]


def test_rescar_fetches_the_casualty_from_rescaps_region_and_returns_left(rescue: Run) -> None:
    result = rescue.result
    events = result.events
    sensed = first(events, "ENV_UPDATE", "ground_casualty = 1")
    signal = first(events, "SIGNAL_SENT", "find_casualty = 1")
    assert signal.instance == "resCapExecutor" and float(signal.time) == float(sensed.time)
    target = signal.args[3]
    woken = first(events, "ENV_UPDATE", "find_casualty = 1")
    assert woken.instance == "resCarExecutor" and float(woken.time) == float(sensed.time)
    car = result.world.vehicle("ResCar")
    reached = [t for t, d in _distance(car, target) if d < 1e-6]
    assert reached and reached[0] > float(sensed.time)
    done = first(events, "ACTIONFINISHED", "any_region")
    assert float(done.time) > reached[-1]
    home = [s for s in car.samples if s.t >= float(done.time)]
    assert home and all(s.piece == "p1" for s in home)  # back in left, where it started
    assert "left" in car.decomposition.piece("p1").regions
    # ResCap stayed over the casualty the whole time, then patrols again
    released = first(events, "ENV_UPDATE", "ground_casualty = 0")
    assert released.instance == "resCapExecutor" and float(released.time) >= float(done.time)
    drone = states(result, "resCapExecutor")
    waiting = [s for s in drone if float(sensed.time) < s.t <= float(released.time)]
    assert waiting and {s.piece for s in waiting} == {target}
    later = [s.piece for s in drone if s.t > float(released.time)]
    assert len(set(later)) >= 3
    assert first(events, "MOVEFINISHED", after=float(released.time)).instance == "resCapMove"


def test_the_car_crosses_the_no_fly_zone_but_the_drone_does_not(rescue: Run) -> None:
    world = rescue.result.world
    nofly = world.decomposition.region_map.region("nofly").polygon.buffer(-1e-6)
    drone = LineString([(s.x, s.y) for s in world.vehicle("ResCap").samples])
    car = LineString([(s.x, s.y) for s in world.vehicle("ResCar").samples])
    assert not drone.intersects(nofly)
    assert car.intersects(nofly)  # the shortest way for a car; only aircraft must avoid it


def test_rescar_stays_home_until_it_is_woken(rescue: Run) -> None:
    result = rescue.result
    woken = float(first(result.events, "ENV_UPDATE", "find_casualty = 1").time)
    start = result.world.vehicle("ResCar").samples[0]
    before = [s for s in result.world.vehicle("ResCar").samples if s.t <= woken]
    assert all((s.x, s.y) == (start.x, start.y) for s in before)
    assert all(not s.flags["any_region"] for s in states(result, "resCarExecutor") if s.t <= woken)


def test_the_team_trajectory_picture_is_written(rescue: Run) -> None:
    png = rescue.result.files["trajectories"]
    assert png == rescue.out / "trajectories.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (rescue.out / "deployment" / "simulation.yaml").is_file()


def test_the_alarm_sounds_while_the_patrol_sees_the_enemy(alarm: Run) -> None:
    result = alarm.result
    events = result.events
    enemy = float(first(events, "ENV_UPDATE", "enemy = 1").time)
    woken = first(events, "ENV_UPDATE", "a_find_enemy = 1")
    assert woken.instance == "alarmExecutor" and float(woken.time) == enemy
    gone = float(first(events, "ENV_UPDATE", "enemy = 0").time)
    robot = result.world.vehicle("Alarm")
    sounding = [s.t for s in robot.samples if "alarm" in s.actions]
    assert sounding and enemy <= sounding[0] <= enemy + 1 and sounding[-1] <= gone + 1
    # an interruptible action that was stopped never reports that it finished
    assert not result.events_named("ACTIONFINISHED", "alarm_alarm")
    post = robot.decomposition.pieces_of("post")[0].polygon
    assert all(post.covers(Point(s.x, s.y)) for s in robot.samples)
    patrol = states(result, "patrolExecutor")
    stopped = [s for s in patrol if enemy < s.t <= gone]
    assert stopped and len({s.piece for s in stopped}) == 1  # A stops where it is


def test_the_clearer_goes_around_the_lake_to_the_mine_and_back(landmine: Run) -> None:
    result = landmine.result
    events = result.events
    signal = first(events, "SIGNAL_SENT", "find_landmine = 1")
    target = signal.args[3]
    clearer = result.world.vehicle("Clearer")
    reached = [t for t, d in _distance(clearer, target) if d < 1e-6]
    assert reached and reached[0] > float(signal.time)
    done = first(events, "ACTIONFINISHED", "any_region")
    cleared = first(events, "ENV_UPDATE", "landmine = 0")
    assert cleared.instance == "landmineExecutor" and float(cleared.time) >= float(done.time)
    lake = result.world.decomposition.region_map.region("lake").polygon.buffer(-1e-6)
    for name in ("Clearer", "Landmine"):
        path = LineString([(s.x, s.y) for s in result.world.vehicle(name).samples])
        assert not path.intersects(lake)
    assert clearer.samples[-1].piece == clearer.samples[0].piece == "p1"  # the depot
    assert "depot" in clearer.decomposition.piece("p1").regions
