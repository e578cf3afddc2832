"""LOAD_STRATEGY replaces the strategy at run time when the current state is in the new one."""

from __future__ import annotations

from pathlib import Path

from fprimepy import CmdResponse
from fprimepy.formats import write_automaton
from fprimepy.logic import Automaton, AutState
from tests.mission.parts import patrol
from tests.mission.test_executor import deployment


def renumbered(aut: Automaton, shift: int) -> Automaton:
    states = {
        sid + shift: AutState(
            sid + shift, s.inputs, s.outputs, s.rank, tuple(x + shift for x in s.successors)
        )
        for sid, s in aut.states.items()
    }
    return Automaton(
        aut.env_vars,
        aut.sys_vars,
        states,
        tuple(i + shift for i in aut.initial),
        aut.region_encoding,
    )


async def test_reload_continues_from_the_equivalent_state(tmp_path: Path) -> None:
    new = write_automaton(renumbered(patrol(), 10), tmp_path / "new.json")
    dep, seen = deployment(tmp_path)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        assert await dep.command("executor.LOAD_STRATEGY", [str(new)]) is CmdResponse.OK
        await dep.clock.sleep(10.0)
    (loaded,) = [e.text for e in seen if e.name == "STRATEGY_LOADED"]
    assert loaded == f"[Patrol] Strategy {new} loaded; continuing from state #10"
    later = [e.text for e in seen if e.name == "SHOW_TRANSITION"][-1]
    assert "State #1" in later  # the new numbering: 11 is r2


async def test_reload_is_refused_when_the_current_state_is_not_in_the_new_strategy(
    tmp_path: Path,
) -> None:
    aut = patrol()
    alarm = AutState(2, aut.states[2].inputs, aut.states[2].outputs, 0, (2,))
    only_enemy = Automaton(aut.env_vars, aut.sys_vars, {2: alarm}, (2,), aut.region_encoding)
    new = write_automaton(only_enemy, tmp_path / "other.json")
    dep, seen = deployment(tmp_path)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        assert (
            await dep.command("executor.LOAD_STRATEGY", [str(new)]) is CmdResponse.EXECUTION_ERROR
        )
    (refused,) = [e for e in seen if e.name == "STRATEGY_REFUSED"]
    assert refused.text == f"[Patrol] Strategy {new} refused: no state matches the current state #0"
    assert refused.severity.name == "WARNING_HI"


async def test_reload_of_a_missing_file_is_refused(tmp_path: Path) -> None:
    dep, seen = deployment(tmp_path)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        assert (
            await dep.command("executor.LOAD_STRATEGY", [str(tmp_path / "nope.json")])
            is CmdResponse.EXECUTION_ERROR
        )
    assert [e.name for e in seen].count("STRATEGY_REFUSED") == 1
