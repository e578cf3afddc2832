"""`fprimepy demo rescap` (thesis §5.2): checked from the events and samples of a real run."""

from __future__ import annotations

import itertools
import json

from shapely.geometry import LineString, Point

from tests.sim.conftest import Run, first, states

PATROL = {"left", "up", "down", "right"}


def test_the_log_has_the_shape_of_figure_5_9(rescap: Run) -> None:
    events = rescap.result.events
    names = [e.name for e in events if e.instance.startswith("resCap")]
    order = ["INIT_SUCC", "START_RECV", "STARTFINISHED", "SHOW_TRANSITION"]
    assert [n for n in names if n in order][:4] == order
    assert names[-1] == "STOP_RECV"
    take_off = first(events, "STARTFINISHED")
    assert float(take_off.time) == 9.0  # autostart at 1 s, 20 m at 2.5 m/s: the thesis's 8 s
    assert "@Region: p1(left)." in first(events, "SHOW_TRANSITION").text
    assert {"MOVEFINISHED", "STAYFINISHED", "ENV_UPDATE", "ACTIONFINISHED"} <= set(names)


def test_the_drone_patrols_all_four_areas_before_the_casualty(rescap: Run) -> None:
    casualty = float(first(rescap.result.events, "ENV_UPDATE", "ground_casualty = 1").time)
    run = states(rescap.result, "resCapExecutor")
    assert {r for s in run if s.t < casualty for r in s.regions} >= PATROL
    assert "nofly" not in {r for s in run for r in s.regions}


def test_an_enemy_is_attacked_then_attack_mode_then_attack_over(rescap: Run) -> None:
    result = rescap.result
    events = result.events
    enemy = first(events, "ENV_UPDATE", "enemy = 1")
    attacked = first(events, "ACTIONFINISHED", "attack has", after=float(enemy.time) - 1e-9)
    # attack is async, uninterruptible: it takes the descent (20 m -> 5 m at 2.5 m/s)
    assert float(attacked.time) - float(enemy.time) >= 5.9
    run = states(result, "resCapExecutor")
    attacking = [s for s in run if s.flags["attack"]]
    mode = [s for s in run if s.flags["attack_mode"]]
    assert attacking and mode
    assert attacking[0].t < mode[0].t
    gone = first(events, "ENV_UPDATE", "enemy = 0")
    over = first(events, "ACTIONFINISHED", "attack_over", after=float(gone.time) - 1e-9)
    assert float(over.time) == float(gone.time)  # attack_over is sync: done in the step
    assert all(s.t <= float(gone.time) + 3 for s in mode)
    # stay there while attacking: the piece of an attack state is the previous state's
    for before, now in itertools.pairwise(run):
        if now.flags["attack"]:
            assert now.piece == before.piece
    drone = result.world.vehicle("ResCap")
    low = [s.z for s in drone.samples if float(attacked.time) <= s.t <= float(gone.time)]
    assert low and max(low) == min(low) == 5.0
    assert drone.samples[-1].z == 20.0  # climbed back


def test_a_casualty_is_photographed_once_and_the_drone_stays(rescap: Run) -> None:
    result = rescap.result
    events = result.events
    seen = first(events, "ENV_UPDATE", "ground_casualty = 1")
    gone = first(events, "ENV_UPDATE", "ground_casualty = 0")
    photos = result.events_named("ACTIONFINISHED", "resCap_take_photo")
    assert [float(e.time) for e in photos] == [float(seen.time)]  # sync: at once, once
    (photo,) = result.world.photos
    assert photo.path.is_file() and photo.path.parent == rescap.out / "photos"
    during = [
        s for s in states(result, "resCapExecutor") if float(seen.time) < s.t <= float(gone.time)
    ]
    assert during and all(s.flags["take_photo"] for s in during)
    assert len({s.piece for s in during}) == 1
    held = [
        s
        for s in result.world.vehicle("ResCap").samples
        if float(seen.time) + 2 <= s.t <= float(gone.time)
    ]
    assert len({(s.x, s.y) for s in held}) == 1  # it stopped where it was
    after = [s for s in states(result, "resCapExecutor") if s.t > float(gone.time) + 3]
    assert after and not any(s.flags["take_photo"] for s in after)
    assert len({s.piece for s in after}) > 1  # patrolling again


def test_the_drone_never_enters_the_no_fly_zone(rescap: Run) -> None:
    nofly = rescap.result.world.decomposition.region_map.region("nofly").polygon
    samples = rescap.result.world.vehicle("ResCap").samples
    assert len(samples) > 900
    assert not any(nofly.buffer(-1e-6).contains(Point(s.x, s.y)) for s in samples)
    assert not LineString([(s.x, s.y) for s in samples]).intersects(nofly.buffer(-1e-6))


def test_every_move_arrives_at_the_point_of_its_piece(rescap: Run) -> None:
    result = rescap.result
    drone = result.world.vehicle("ResCap")
    for e in result.events_named("MOVEFINISHED", "resCapMove"):
        piece = e.text.split("Arrived at ")[1].rstrip(".")
        t = float(e.time)
        at = min(drone.samples, key=lambda s: abs(s.t - t))
        assert (at.x, at.y) == drone.decomposition.piece(piece).point


def test_the_run_is_much_faster_than_real_time_and_logged_as_json_lines(rescap: Run) -> None:
    result = rescap.result
    assert result.simulated >= 95
    assert result.simulated / result.wall > 20
    lines = (rescap.out / "events.jsonl").read_text(encoding="utf-8").splitlines()
    rows = [json.loads(line) for line in lines]
    assert len(rows) == len(result.events)
    assert [r["time"] for r in rows] == sorted(r["time"] for r in rows)
    assert rows[-1]["event"] == "STOP_RECV"
    samples = json.loads((rescap.out / "trajectories.json").read_text(encoding="utf-8"))
    assert samples["vehicles"]["ResCap"]["avoid"] == ["nofly"]


def test_every_attack_that_starts_runs_to_its_end(rescap: Run) -> None:
    world = rescap.result.world
    started = [m.t for m in world.marks if m.kind == "action" and m.label == "attack started"]
    finished = [
        float(e.time) for e in rescap.result.events_named("ACTIONFINISHED", "resCap_attack")
    ]
    assert len(started) == len(finished) >= 1
    assert all(f > s for s, f in zip(started, finished, strict=True))
    assert not [m for m in world.marks if m.kind == "stopped"]  # uninterruptible: never stopped


def test_the_robot_publishes_its_pose_as_telemetry(rescap: Run) -> None:
    rows = [
        json.loads(line)
        for line in (rescap.out / "telemetry.jsonl").read_text(encoding="utf-8").splitlines()
    ]
    pieces = {r["value"] for r in rows if r["channel"] == "resCapSim.Piece"}
    assert {"p1", "p4", "p5", "p7", "p8", "p11"} <= pieces
    assert not pieces & {"p2", "p6", "p10", "p12"}  # the no-fly pieces
    heights = [r["value"] for r in rows if r["channel"] == "resCapSim.Altitude"]
    assert heights[0] == 0.0 and max(heights) == 20.0 and min(heights[1:]) < 20.0
    assert any(
        r["channel"] == "resCapSim.ActiveActions" and r["value"] == "take_photo" for r in rows
    )
