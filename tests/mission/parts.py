"""A tiny patrol mission with a hand-made strategy, for the mission component tests."""

from __future__ import annotations

from typing import Any

from fprimepy.components.mission import InterruptibleAction, SyncAction
from fprimepy.logic import Automaton, AutState, RegionEncoding


class Alarm(InterruptibleAction):
    """Sounds until stopped; its start phase ends at once."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.commands: list[tuple[float, str]] = []

    def act(self, flag: int) -> bool:
        if flag in (0, 2):
            self.commands.append((self.clock.now(), "start" if flag == 0 else "stop"))
        return super().act(flag)

    async def perform(self) -> None:
        self.mark_started()
        await self.clock.sleep(1e9)


class Photo(SyncAction):
    def perform(self) -> None:
        self.taken = getattr(self, "taken", 0) + 1


ENC = RegionEncoding(regions=("r1", "r2"), bits=("bit0",))


def state(
    sid: int, enemy: bool, region: str, alarm: bool, succ: tuple[int, ...], rank: int = 0
) -> AutState:
    bits = ENC.valuation_of(region)
    return AutState(sid, {"enemy": enemy}, {"alarm": alarm, "photo": False, **bits}, rank, succ)


def patrol(strict: bool = False) -> Automaton:
    """Patrol r1 <-> r2; with an enemy, sound the alarm where you are. ``strict``: state 1 allows no enemy."""
    states = [
        state(0, False, "r1", False, (1, 2)),
        state(1, False, "r2", False, (0,) if strict else (0, 3), rank=1),
        state(2, True, "r1", True, (2, 0)),
        state(3, True, "r2", True, (3, 1)),
    ]
    return Automaton(
        env_vars=("enemy",),
        sys_vars=("alarm", "photo", "bit0"),
        states={s.id: s for s in states},
        initial=(0,),
        region_encoding=ENC,
    )


TOPOLOGY = """\
topology: Patrol
clock: virtual
instances:
  cmdDisp:     {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x100}
  eventLogger: {class: fprimepy.components.svc.EventLogger, base_id: 0x200, queue_size: 1000}
  tlmStore:    {class: fprimepy.components.svc.TelemetryStore, base_id: 0x300}
  prmDb:       {class: fprimepy.components.svc.PrmDb, base_id: 0x400}
  simManager:  {class: fprimepy.components.mission.SimManager, base_id: 0x500}
  envManager:  {class: fprimepy.components.mission.EnvManager, base_id: 0x600, init: {sensors: [enemy]}}
  controller:  {class: fprimepy.components.mission.Controller, base_id: 0x700, init: {mission: Patrol}}
  executor:    {class: fprimepy.components.mission.Executor, base_id: 0x800, queue_size: 64,
                init: {mission: Patrol, spec: specs/patrol.txt, sensors: [enemy], actions: [alarm, photo],
                       region_names: {r1: [left], r2: [right]}}}
  start:       {class: fprimepy.components.mission.StartAction, base_id: 0x900, init: {mission: Patrol, duration: 2.0}}
  move:        {class: fprimepy.components.mission.MoveAction, base_id: 0xA00, init: {mission: Patrol, travel_time: 5.0, region: r1}}
  alarm:       {class: tests.mission.parts.Alarm, base_id: 0xB00, init: {mission: Patrol, action: alarm}}
  photo:       {class: tests.mission.parts.Photo, base_id: 0xC00, init: {mission: Patrol, action: photo}}
connections:
  - simManager.simControlOut[0] -> controller.simControlIn
  - envManager.envSetOut[0] -> executor.envSetIn
  - controller.exeCtrlOut -> executor.exeCtrlIn
  - controller.wakeOut -> executor.wakeIn
  - executor.callbackOut -> controller.callbackIn
  - executor.startOut -> start.actIn
  - executor.moveOut -> move.moveIn
  - executor.actOut[0] -> alarm.actIn
  - executor.actOut[1] -> photo.actIn
patterns: {command: cmdDisp, event: eventLogger, telemetry: tlmStore, param: prmDb}
"""
