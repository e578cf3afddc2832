"""The simulator's components refuse what they cannot do, when the deployment is built."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.components.sim import SimSyncAction, SimUninterruptibleAction, make_behaviour
from fprimepy.demos import SPECS
from fprimepy.errors import InputError
from fprimepy.maps import Decomposition
from fprimepy.sim import GroundVehicle, World
from fprimepy.spec import compile_path


def _rescap_map() -> Decomposition:
    d: Decomposition | None = compile_path(SPECS / "rescap" / "rescap.yaml").decomposition
    assert d is not None
    return d


MAP = _rescap_map()


def _world() -> World:
    world = World(MAP)
    world.add(GroundVehicle("Car", MAP, start=MAP.piece("p1").point, speed=10))
    return world


def test_a_trip_cannot_be_a_sync_action() -> None:
    with pytest.raises(
        ValueError, match="action any_region is sync, which the 'fetch' behaviour cannot be"
    ):
        SimSyncAction(
            "car_any_region", world=_world(), vehicle="Car", action="any_region", behaviour="fetch"
        )
    action = SimUninterruptibleAction(
        "car_any_region", world=_world(), vehicle="Car", behaviour={"do": "fetch"}
    )
    assert action.kind_name == "async_uninterruptible" and action.behaviour.name == "fetch"


def test_an_unknown_behaviour_names_the_known_ones() -> None:
    with pytest.raises(ValueError, match=r"unknown action behaviour 'fly'.*descend"):
        make_behaviour("fly")


def test_a_bad_behaviour_in_a_scenario_is_an_input_error_naming_the_instance(
    tmp_path: Path,
) -> None:
    from fprimepy.codegen import generate
    from fprimepy.sim import load_scenario, prepare, simulate

    folder = tmp_path / "deployment"
    generate(SPECS / "rescap" / "rescap.yaml", folder, title="ResCap")
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "robots:\n  ResCap:\n    vehicle: quadrotor\n    actions: {take_photo: fetch}\n",
        encoding="utf-8",
    )
    sim = prepare(folder, load_scenario(bad), tmp_path / "out")
    with pytest.raises(InputError, match="instance resCap_take_photo: action take_photo is sync"):
        simulate(sim, trajectories=False, gif=False, strategy=False)
