"""A mission without a scenario runs in an environment generated from it (``fprimepy demo FILE``)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.core.fw import EventRecord
from fprimepy.demos import run_demo
from fprimepy.logic import Automaton, AutState
from fprimepy.sim import SimulationResult, load_scenario
from fprimepy.sim.environment import GeneratedEnvironment
from fprimepy.sim.runner import Robot
from tests.shared import shared_path

CORPUS = shared_path("corpus/ltlmop")
FIREFIGHTING = CORPUS / "firefighting" / "firefighting.spec"


def _accepts(aut: Automaton, state: int, sensed: Mapping[str, bool]) -> bool:
    """Whether ``state`` has a successor whose inputs are the sensed values (the executor's
    Algorithm 3-1 finds a next state)."""
    return any(
        all(aut.states[t].inputs.get(s, False) == v for s, v in sensed.items())
        for t in aut.states[state].successors
    )


def _changes(result: SimulationResult) -> list[tuple[EventRecord, int, dict[str, bool]]]:
    """Every sensor change the environment made (``envManager.ENV_SET``), with the state the
    robot was in then (its last ``SHOW_TRANSITION``) and the sensed values after the change."""
    (robot,) = result.robots
    sensed = dict.fromkeys(robot.sensors, False)
    state: int | None = None
    found = []
    for e in result.events:
        if e.name == "SHOW_TRANSITION":
            state = int(e.args[1])
        elif e.name == "ENV_SET":
            sensor, value = str(e.args[0]), bool(e.args[1])
            sensed[sensor] = value
            assert state is not None, "a sensor changed before the robot had a state"
            found.append((e, state, dict(sensed)))
    return found


@pytest.mark.slow
@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_generated_environment_offers_only_inputs_the_strategy_accepts(
    tmp_path: Path, seed: int
) -> None:
    logged: list[str] = []
    result = run_demo(
        str(FIREFIGHTING),
        tmp_path,
        duration=120.0,
        seed=seed,
        log=logged.append,
        gif=False,
        strategy=False,
        trajectories=False,
    )
    assert (
        f"no scenario: a generated environment is used (seed {seed}, 120 s; each sensor "
        "changed now and then, only as the strategy accepts)"
    ) in logged
    aut = result.robots[0].automaton
    assert isinstance(aut, Automaton)
    changes = _changes(result)
    assert len(changes) >= 4
    for event, state, sensed in changes:
        assert _accepts(aut, state, sensed), (event.time, state, sensed)
    # so the executor never finds the environment against its assumptions
    assert not result.events_named("ASSUMPTION_VIOLATED")
    # what it did is a scenario file that replays it
    played = load_scenario(tmp_path / "generated-scenario.yaml")
    assert [(s.at, s.set) for s in played.timeline] == [
        (float(e.time), ((str(e.args[0]), bool(e.args[1])),)) for e, _, _ in changes
    ]
    assert played.duration == 120.0
    assert set(played.robots) == {"Firefighting"}


@pytest.mark.slow
@pytest.mark.usefixtures("corpus")
def test_demo_of_an_ltlmop_spec_without_a_scenario_runs_to_the_end(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("COLUMNS", "250")
    out = tmp_path / "ff"
    assert main(["demo", str(FIREFIGHTING), "--out", str(out), "--no-gif"]) == 0
    text = capsys.readouterr().out
    assert (
        "no scenario: a generated environment is used (seed 0, 60 s; each sensor changed now "
        "and then, only as the strategy accepts)"
    ) in text
    assert "firefighting: 60.1 s simulated" in text
    # the robot starts where the strategy does: LTLMoP's porch, piece p3 of its RegionMapping
    assert "@Region: p3(porch)." in text
    assert "envManager.ENV_SET: Environment:" in text
    for name in ("generated-scenario.yaml", "trajectories.png", "Firefighting-strategy.png"):
        assert (out / name).is_file(), name
    # the same run again, from the scenario it wrote
    again = tmp_path / "again"
    replay = ["demo", str(FIREFIGHTING), "--scenario", str(out / "generated-scenario.yaml")]
    assert main([*replay, "--out", str(again), "--no-gif"]) == 0
    replayed = capsys.readouterr().out
    assert "generated environment" not in replayed

    def shown(log: str) -> list[str]:
        return [line for line in log.splitlines() if "SHOW_TRANSITION" in line]

    assert shown(replayed) == shown(text)


def _robot(aut: Automaton) -> Robot:
    from fprimepy.spec import compile_path

    spec = Path(__file__).resolve().parents[2] / "specs" / "rescar" / "rescar.yaml"
    decomposition = compile_path(spec).decomposition
    assert decomposition is not None
    return Robot("r", "R", ("x", "y"), (), decomposition, aut, "p1")


def test_a_change_is_made_only_when_the_robots_state_accepts_it() -> None:
    # 0 -> 1 when x rises; 0 -> 2 when y rises, but 2 must see y fall at once (an assumption
    # "if you were in 2 then do not y"): y rising is refused, the robot would be stuck in 2
    states = {
        0: AutState(0, {"x": False, "y": False}, {}, 0, (0, 1, 2)),
        1: AutState(1, {"x": True, "y": False}, {}, 0, (0, 1)),
        2: AutState(2, {"x": False, "y": True}, {}, 0, (0,)),
        3: AutState(3, {"x": True, "y": False}, {}, 0, (3,)),  # x stays on for good
    }
    env = GeneratedEnvironment([_robot(Automaton(("x", "y"), (), states, (0,)))], duration=80.0)
    assert env.times and all(0 < t < 80 for t in env.times)
    assert env.choose(5.0) is None  # the robot has no state yet
    env.observe("R", 0)
    assert env.accepted("x", True) and not env.accepted("y", True)
    step = env.choose(6.0)
    assert step is not None and step.set == (("x", True),)
    env.observe("R", 1)
    assert not env.accepted("y", True)  # x and y together: no successor of 1
    # heading for state 3 while still in 1: only a change both accept
    assert env.accepted("x", False) and not env.accepted("x", False, {"R": 3})
    step = env.choose(7.0)
    assert step is not None and step.set == (("x", False),)
    assert env.repair(7.5, "R") is None  # 1 goes on with x = 0
    # in state 2 with y on, the robot could go nowhere: y is turned off at once
    env.sensed["y"] = True
    env.observe("R", 2)
    repaired = env.repair(8.0, "R")
    assert repaired is not None and repaired.set == (("y", False),)
    assert [s.at for s in env.steps] == [6.0, 7.0, 8.0]


def test_the_same_seed_gives_the_same_times() -> None:
    states = {0: AutState(0, {"x": False}, {}, 0, (0,))}
    aut = Automaton(("x",), (), states, (0,))
    first = GeneratedEnvironment([_robot(aut)], duration=60.0, seed=3)
    assert GeneratedEnvironment([_robot(aut)], duration=60.0, seed=3).times == first.times
    assert GeneratedEnvironment([_robot(aut)], duration=60.0, seed=4).times != first.times
    # a sensor another robot drives is never changed: nothing left to change, no times
    assert GeneratedEnvironment([_robot(aut)], duration=60.0, driven={"x", "y"}).times == ()
