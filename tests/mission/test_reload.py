"""LOAD_STRATEGY replaces the strategy at run time when the current state is in the new one."""

from __future__ import annotations

import asyncio
import contextlib
import os
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from fprimepy import CmdResponse, EventRecord
from fprimepy.components.mission import Assumption, Executor
from fprimepy.components.mission import executor as executor_module
from fprimepy.formats import write_automaton
from fprimepy.logic import Automaton, AutState, Implies, Next, Not, Strategy, Var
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
    photographing = {  # complete, but every state takes photos: none is the current one
        sid: AutState(sid, s.inputs, {**s.outputs, "photo": True}, s.rank, s.successors)
        for sid, s in aut.states.items()
    }
    other = Automaton(aut.env_vars, aut.sys_vars, photographing, aut.initial, aut.region_encoding)
    new = write_automaton(other, tmp_path / "other.json")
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


# ---------------------------------------------------------------- hostile files (issue #14)
def _feed_if_opened(fifo: Path, seconds: float = 5.0) -> threading.Thread:
    """Write junk into ``fifo`` once someone opens it to read (so that a reader that blocks on it
    gets an end of file instead of hanging the test); gives up after ``seconds``."""

    def feed() -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
            except OSError:  # ENXIO: no reader (yet)
                time.sleep(0.02)
                continue
            with contextlib.suppress(OSError):
                os.write(fd, b"junk")
            os.close(fd)
            return

    thread = threading.Thread(target=feed, daemon=True)
    thread.start()
    return thread


async def _refused(tmp_path: Path, path: str, **executor: Any) -> tuple[str, list[EventRecord]]:
    """LOAD_STRATEGY ``path`` during a patrol: it is refused, the deployment answers a command at
    once and the robot patrols on. The refusal's reason, and the events."""
    dep, seen = deployment(tmp_path, **executor)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        response = await asyncio.wait_for(dep.command("executor.LOAD_STRATEGY", [path]), 10)
        assert response is CmdResponse.EXECUTION_ERROR
        assert await asyncio.wait_for(dep.command("cmdDisp.CMD_NO_OP"), 5) is CmdResponse.OK
        await dep.clock.sleep(10.0)
    (refused,) = [e for e in seen if e.name == "STRATEGY_REFUSED"]
    assert refused.severity.name == "WARNING_HI"
    prefix = f"[Patrol] Strategy {path} refused: "
    assert refused.text.startswith(prefix)
    moves = [e.text for e in seen if e.name == "SHOW_TRANSITION" and e.time > refused.time]
    assert any("State #1" in m for m in moves) and any("State #0" in m for m in moves)
    return refused.text[len(prefix) :], seen


@pytest.mark.parametrize(
    ("special", "kind"),
    [("/dev/zero", "a character device"), ("fifo", "a FIFO"), ("folder", "a folder")],
)
async def test_reload_of_what_is_not_a_regular_file_is_refused_without_reading_it(
    tmp_path: Path, special: str, kind: str
) -> None:
    path = Path(special)
    if special == "fifo":
        path = tmp_path / "strategy.fifo"
        os.mkfifo(path)
        _feed_if_opened(path)
    elif special == "folder":
        path = tmp_path / "strategy.json"
        path.mkdir()
    reason, _ = await _refused(tmp_path, str(path))
    assert reason == f"not a regular file ({kind})"


async def test_reload_of_a_file_over_the_size_limit_is_refused_naming_its_size_and_the_limit(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    new = write_automaton(renumbered(patrol(), 10), tmp_path / "new.json")
    monkeypatch.setattr(executor_module, "MAX_STRATEGY_BYTES", 100, raising=False)
    reason, _ = await _refused(tmp_path, str(new))
    size = new.stat().st_size
    assert reason == f"{size} bytes, more than the limit of 100 bytes (100 bytes)"


def test_the_stated_strategy_size_limit_is_64_mib() -> None:
    assert getattr(executor_module, "MAX_STRATEGY_BYTES", None) == 64 << 20


async def test_reload_of_a_strategy_with_a_dead_end_is_refused_and_the_old_one_runs_on(
    tmp_path: Path,
) -> None:
    aut = patrol()
    states = dict(aut.states)
    states[1] = AutState(1, states[1].inputs, states[1].outputs, 1, ())  # r2 goes nowhere
    dead = Automaton(aut.env_vars, aut.sys_vars, states, aut.initial, aut.region_encoding)
    new = write_automaton(dead, tmp_path / "dead.json")
    reason, _ = await _refused(tmp_path, str(new))
    assert reason == "state #1 has no successor: the robot would stop there"


async def test_reload_of_a_strategy_without_a_successor_for_an_admissible_input_is_refused(
    tmp_path: Path,
) -> None:
    new = write_automaton(patrol(strict=True), tmp_path / "strict.json")  # r2: no enemy expected
    reason, _ = await _refused(tmp_path, str(new))
    assert reason == "state #1 has no successor for enemy[1]: the robot would stop there"


async def test_reload_accepts_a_strategy_whose_missing_inputs_the_assumptions_rule_out(
    tmp_path: Path,
) -> None:
    new = write_automaton(patrol(strict=True), tmp_path / "strict.json")
    never = Assumption("in r2 the enemy never comes", Implies(Var("bit0"), Not(Next(Var("enemy")))))
    dep, seen = deployment(tmp_path, assumptions=[never])
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        assert await dep.command("executor.LOAD_STRATEGY", [str(new)]) is CmdResponse.OK
    assert [e.name for e in seen].count("STRATEGY_LOADED") == 1


async def test_a_strategy_loads_off_the_loop_while_the_deployment_answers_and_time_waits(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    new = write_automaton(renumbered(patrol(), 10), tmp_path / "new.json")
    release, reading = threading.Event(), threading.Event()
    load = Executor._load

    def slow_load(self: Executor, path: str) -> Strategy:
        reading.set()
        release.wait(3.0)  # a big file: on the event loop, everything would wait for it
        return load(self, path)

    monkeypatch.setattr(Executor, "_load", slow_load)
    dep, seen = deployment(tmp_path)
    async with dep.running():
        await dep.command("simManager.START")
        await dep.clock.sleep(3.0)
        loading = asyncio.ensure_future(dep.command("executor.LOAD_STRATEGY", [str(new)]))
        for _ in range(200):  # bounded: the read has started in its thread
            if reading.is_set():
                break
            await asyncio.sleep(0.01)
        at = dep.clock.now()
        assert await asyncio.wait_for(dep.command("cmdDisp.CMD_NO_OP"), 2) is CmdResponse.OK
        assert not loading.done()
        assert dep.clock.now() == at  # virtual time waits for the work off the loop
        release.set()
        assert await asyncio.wait_for(loading, 10) is CmdResponse.OK
        await dep.clock.sleep(10.0)
    assert [e.name for e in seen].count("STRATEGY_LOADED") == 1
