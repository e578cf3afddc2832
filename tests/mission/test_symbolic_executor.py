"""The executor runs a symbolic strategy (BDDs, stepped at run time) as it runs an explicit one."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from fprimepy import CmdResponse
from fprimepy.files import write_atomic
from fprimepy.formats import to_bdd_json
from fprimepy.logic import (
    Conjunct,
    GR1Game,
    Iff,
    Implies,
    Next,
    Not,
    SymbolicAutomaton,
    Var,
)
from fprimepy.synth import solve
from tests.mission.parts import ENC
from tests.mission.test_executor import deployment, mission_log
from tests.mission.test_reload import _refused


def patrol_game() -> GR1Game:
    """The patrol of ``tests.mission.parts``: r1 <-> r2; with an enemy, stay and sound the alarm."""
    enemy, alarm, photo, bit0 = Var("enemy"), Var("alarm"), Var("photo"), Var("bit0")
    return GR1Game(
        env_vars=("enemy",),
        sys_vars=("alarm", "photo", "bit0"),
        env_init=(Conjunct(Not(enemy)),),
        sys_init=(Conjunct(Not(bit0)), Conjunct(Not(alarm)), Conjunct(Not(photo))),
        sys_safety=(
            Conjunct(Iff(Next(alarm), Next(enemy))),
            Conjunct(Not(Next(photo))),
            Conjunct(Implies(Next(enemy), Iff(Next(bit0), bit0))),
        ),
        env_liveness=(Conjunct(Not(enemy)),),
        sys_liveness=(Conjunct(Not(bit0)), Conjunct(bit0)),
        region_encoding=ENC,
    )


def symbolic_patrol() -> SymbolicAutomaton:
    return solve(patrol_game(), semantics="robotics").controller()


async def test_a_symbolic_strategy_patrols_and_sounds_the_alarm_where_it_is(
    tmp_path: Path,
) -> None:
    strategy = symbolic_patrol()
    dep, seen = deployment(tmp_path, automaton=strategy)
    async with dep.running():
        assert await dep.command("simManager.START") is CmdResponse.OK
        await dep.clock.sleep(23.5)
        await dep.command("envManager.SET_ENV", ["enemy", True])
        await dep.clock.sleep(6.0)
    shown = [line for line in mission_log(seen) if "SHOW_TRANSITION" in line]
    calm = "@Sensor: enemy[0]; @Action: alarm[0] photo[0]; @Customs: ; @Region:"
    # staying in r1 meets r1's goal (the counter moves on: state 3), then it patrols
    assert shown[:5] == [
        f"  2.0 executor.SHOW_TRANSITION: [Patrol] State #0 === {calm} r1(left).",
        f"  7.5 executor.SHOW_TRANSITION: [Patrol] State #3 === {calm} r1(left).",
        f" 12.5 executor.SHOW_TRANSITION: [Patrol] State #1 === {calm} r2(right).",
        f" 17.5 executor.SHOW_TRANSITION: [Patrol] State #3 === {calm} r1(left).",
        f" 22.5 executor.SHOW_TRANSITION: [Patrol] State #1 === {calm} r2(right).",
    ]
    number = int(shown[-1].split("State #", 1)[1].split(" ", 1)[0])
    assert "@Sensor: enemy[1]; @Action: alarm[1] photo[0]; @Customs: ; @Region: r2" in shown[-1]
    # the number is the strategy's own: decoded, it is the state the text describes
    assert strategy.state(number).inputs == {"enemy": True}
    assert strategy.region(number) == "r2"


async def test_reload_of_a_symbolic_strategy_continues_from_the_equivalent_state(
    tmp_path: Path,
) -> None:
    strategy = symbolic_patrol()
    new = write_atomic(tmp_path / "patrol.bdd.json", to_bdd_json(strategy))
    dep, seen = deployment(tmp_path)  # the explicit patrol, until the reload
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        assert await dep.command("executor.LOAD_STRATEGY", [str(new)]) is CmdResponse.OK
        await dep.clock.sleep(20.0)
    first = strategy.find({"enemy": False}, {"alarm": False, "photo": False, "bit0": False})
    (loaded,) = [e.text for e in seen if e.name == "STRATEGY_LOADED"]
    assert loaded == f"[Patrol] Strategy {new} loaded; continuing from state #{first}"
    later = [e.text for e in seen if e.name == "SHOW_TRANSITION" and float(e.time) > 3.0]
    assert any("@Region: r2(right)" in t for t in later)
    assert any("@Region: r1(left)" in t for t in later[1:])


async def test_reload_of_a_symbolic_strategy_without_a_move_for_an_enemy_is_refused(
    tmp_path: Path,
) -> None:
    strategy = symbolic_patrol()
    bdd = strategy.bdd
    no_enemy = ~bdd.var("enemy'")
    stuck = dataclasses.replace(strategy, moves=tuple(m & no_enemy for m in strategy.moves))
    new = write_atomic(tmp_path / "stuck.bdd.json", to_bdd_json(stuck))
    reason, _ = await _refused(tmp_path, str(new))
    assert reason.endswith("has no successor for enemy[1]: the robot would stop there")
    assert reason.startswith("state #")


async def test_reload_of_a_broken_symbolic_strategy_file_is_refused_naming_the_node(
    tmp_path: Path,
) -> None:
    text = to_bdd_json(symbolic_patrol())
    broken = text.replace('"nodes": [\n[', '"nodes": [\n[99, 0, 7], [', 1)
    new = write_atomic(tmp_path / "broken.bdd.json", broken)
    reason, _ = await _refused(tmp_path, str(new))
    assert reason == (
        "not a strategy: not a symbolic strategy: node 0 must be [variable, low, high] over "
        "earlier nodes"
    )
