"""The executor on a hand-made strategy, in a real topology on the virtual clock."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fprimepy import CmdResponse, EventRecord
from fprimepy.components.mission import Assumption
from fprimepy.logic import Implies, Next, Not, Var
from fprimepy.topology import Deployment, load_topology
from tests.mission.parts import TOPOLOGY, patrol


def deployment(tmp_path: Path, **executor: Any) -> tuple[Deployment, list[EventRecord]]:
    path = tmp_path / "patrol.yaml"
    path.write_text(TOPOLOGY)
    dep = Deployment(
        load_topology(path), overrides={"executor": {"automaton": patrol(), **executor}}
    )
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    return dep, seen


def mission_log(seen: list[EventRecord]) -> list[str]:
    keep = {
        "INIT_SUCC",
        "START_RECV",
        "STARTFINISHED",
        "SHOW_TRANSITION",
        "MOVEFINISHED",
        "STAYFINISHED",
        "ENV_UPDATE",
        "STOP_RECV",
        "ASSUMPTION_VIOLATED",
        "ACTIONFINISHED",
    }
    return [f"{float(e.time):5.1f} {e.instance}.{e.name}: {e.text}" for e in seen if e.name in keep]


async def test_start_takes_off_then_patrols_committing_each_state_on_arrival(
    tmp_path: Path,
) -> None:
    dep, seen = deployment(tmp_path)
    async with dep.running():
        assert await dep.command("simManager.START") is CmdResponse.OK
        await dep.clock.sleep(13.2)
    # an arrival is committed at the next wake-up (the controller paces these checks every 0.5 s)
    assert mission_log(seen) == [
        "  0.0 executor.INIT_SUCC: [Patrol] Strategy initializes successfully. Specification is located at: [specs/patrol.txt]",
        "  0.0 executor.START_RECV: [Patrol] Simulation Starts --",
        "  2.0 start.STARTFINISHED: [Patrol] Starting actions have finished.",
        "  2.0 executor.SHOW_TRANSITION: [Patrol] State #0 === @Sensor: enemy[0]; @Action: alarm[0] photo[0]; @Customs: ; @Region: r1(left).",
        "  7.0 move.MOVEFINISHED: [Patrol] Arrived at r2.",
        "  7.5 executor.SHOW_TRANSITION: [Patrol] State #1 === @Sensor: enemy[0]; @Action: alarm[0] photo[0]; @Customs: ; @Region: r2(right).",
        " 12.5 move.MOVEFINISHED: [Patrol] Arrived at r1.",
        " 12.5 executor.SHOW_TRANSITION: [Patrol] State #0 === @Sensor: enemy[0]; @Action: alarm[0] photo[0]; @Customs: ; @Region: r1(left).",
    ]
    assert dep["tlmStore"].value("executor.CurrentRegion") == "r1"  # type: ignore[attr-defined]


async def test_environment_change_is_handled_when_it_arrives_not_at_the_next_wake(
    tmp_path: Path,
) -> None:
    dep, seen = deployment(tmp_path)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.3)  # moving r1 -> r2
        await dep.command("envManager.SET_ENV", ["enemy", True])
        changed_at = dep.clock.now()
        await dep.clock.sleep(6.0)
    alarm = dep["alarm"]
    assert alarm.commands[0] == (changed_at, "start")  # type: ignore[attr-defined]
    log = mission_log(seen)
    assert "  3.3 executor.ENV_UPDATE: >> [Patrol] Environment Sensor Updates: enemy = 1" in log
    # retargeted to state 2: sound the alarm and stay in r1 (the move is re-issued to r1)
    assert any("State #2 === @Sensor: enemy[1]; @Action: alarm[1]" in line for line in log)


async def test_unmatched_environment_raises_the_violated_assumption_and_holds(
    tmp_path: Path,
) -> None:
    assumption = Assumption(
        "if you are in r2 then the enemy never comes", Implies(Var("bit0"), Not(Next(Var("enemy"))))
    )
    dep, seen = deployment(tmp_path, automaton=patrol(strict=True), assumptions=[assumption])
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(8.0)  # in r2, state 1, whose only successor expects no enemy
        await dep.command("envManager.SET_ENV", ["enemy", True])
        await dep.clock.sleep(1.0)
    (violation,) = [e for e in seen if e.name == "ASSUMPTION_VIOLATED"]
    assert violation.severity.name == "WARNING_HI"
    assert violation.text == (
        "[Patrol] No successor of state #1 matches enemy[1]: the environment broke "
        '"if you are in r2 then the enemy never comes"; policy: hold'
    )


async def test_continue_policy_jumps_to_the_closest_matching_state(tmp_path: Path) -> None:
    dep, seen = deployment(tmp_path, automaton=patrol(strict=True), policy="continue")
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(8.0)
        await dep.command("envManager.SET_ENV", ["enemy", True])
        await dep.clock.sleep(1.0)
    transitions = [e.text for e in seen if e.name == "SHOW_TRANSITION"]
    assert transitions[-1].startswith("[Patrol] State #3 === @Sensor: enemy[1]")


async def test_pause_stops_the_mission_and_start_resumes_it(tmp_path: Path) -> None:
    dep, seen = deployment(tmp_path)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        await dep.command("simManager.PAUSE")
        await dep.clock.sleep(10.0)
        paused = [e.name for e in seen].count("SHOW_TRANSITION")
        await dep.command("controller.START")
        await dep.clock.sleep(10.0)
    assert paused == 1  # paused while moving: the arrival is not committed
    assert "STOP_RECV" in [e.name for e in seen]
    assert [e.name for e in seen].count("SHOW_TRANSITION") > paused
