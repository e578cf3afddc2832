"""Each action kind speaks the Act protocol as table 3-1 says."""

from __future__ import annotations

from fprimepy.components.mission import (
    InterruptibleAction,
    MoveAction,
    StartAction,
    SyncAction,
    UninterruptibleAction,
)
from fprimepy.components.mission.ports import ACT_START, ACT_STARTED, ACT_STOP, ACT_STOPPED
from fprimepy.testing import ComponentHarness


class Photo(SyncAction):
    def perform(self) -> None:
        self.shots = getattr(self, "shots", 0) + 1


class Alarm(InterruptibleAction):
    pass


class Attack(UninterruptibleAction):
    pass


async def test_sync_action_runs_once_inside_the_call_and_is_finished_at_once() -> None:
    h = ComponentHarness(Photo, init={"mission": "M", "action": "take_photo"})
    assert h.invoke("actIn", 0, ACT_START) is True
    assert h.component.shots == 1
    assert h.invoke("actIn", 0, ACT_STARTED) is True
    assert h.invoke("actIn", 0, ACT_STOP) is False  # cannot be interrupted
    assert h.events["ACTIONFINISHED"][0].text == "[M] Action: take_photo has finished."


async def test_interruptible_action_runs_on_its_own_task_and_stops_when_told() -> None:
    h = ComponentHarness(Alarm, init={"mission": "M", "action": "alarm", "duration": 10.0})
    async with h.running():
        h.invoke("actIn", 0, ACT_START)
        await h.advance(1.0)
        assert h.invoke("actIn", 0, ACT_STARTED) is False
        assert h.invoke("actIn", 0, ACT_STOP) is True
        await h.advance(0.1)
        assert h.invoke("actIn", 0, ACT_STOPPED) is True
    assert h.events["ACTIONFINISHED"] == []


async def test_uninterruptible_action_refuses_to_stop_and_finishes_on_its_own() -> None:
    h = ComponentHarness(Attack, init={"mission": "M", "action": "attack", "duration": 2.0})
    async with h.running():
        h.invoke("actIn", 0, ACT_START)
        await h.advance(1.0)
        assert h.invoke("actIn", 0, ACT_STOP) is False
        assert h.invoke("actIn", 0, ACT_STOPPED) is False
        await h.advance(1.5)
        assert h.invoke("actIn", 0, ACT_STARTED) is True
        assert h.invoke("actIn", 0, ACT_STOPPED) is True
    assert [e.text for e in h.events["ACTIONFINISHED"]] == ["[M] Action: attack has finished."]


async def test_start_action_reports_starting_finished() -> None:
    h = ComponentHarness(StartAction, init={"mission": "ResCap", "duration": 8.0})
    async with h.running():
        h.invoke("actIn", 0, ACT_START)
        await h.advance(8.0)
        assert h.invoke("actIn", 0, ACT_STARTED) is True
    assert h.events["STARTFINISHED"][0].text == "[ResCap] Starting actions have finished."


async def test_move_retargets_and_reports_arrival_and_stay() -> None:
    h = ComponentHarness(MoveAction, init={"mission": "ResCap", "travel_time": 5.0, "region": "p5"})
    async with h.running():
        h.invoke("moveIn", 0, ACT_START, "p11")
        await h.advance(2.0)
        h.invoke("moveIn", 0, ACT_START, "p12")  # the target changed: the old trip is dropped
        await h.advance(4.0)
        assert h.invoke("moveIn", 0, ACT_STARTED, "p12") is False
        await h.advance(1.0)
        assert h.invoke("moveIn", 0, ACT_STARTED, "p12") is True
        h.invoke("moveIn", 0, ACT_START, "p12")
        await h.advance(5.0)
    assert [e.text for e in h.events] == ["[ResCap] Arrived at p12.", "[ResCap] Still Stay at p12."]
    assert [float(e.time) for e in h.events] == [7.0, 12.0]
