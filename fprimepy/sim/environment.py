"""A generated environment, for a mission that comes without a scenario.

``fprimepy demo FILE`` without a scenario runs with one made from the mission itself:

* one ground robot per mission, placed where its strategy starts, fast enough to cross its map in
  about :data:`CROSSING` seconds;
* :data:`DEFAULT_DURATION` seconds of simulated time;
* now and then (every ``duration / 8`` seconds on average, from the seed) one sensor changes.
  Which one is chosen at that moment, among the changes the strategy accepts: a change is offered
  only when the state every robot sensing it is in has a successor for the new sensor values (what
  the executor looks for, :func:`~fprimepy.components.mission.strategy.matching_successors`), and
  each such successor has one for them too; the state it is heading for is checked the same way.
  A strategy has no successor for a move the environment's assumptions forbid, so the environment
  keeps to its assumptions; when no change is accepted, none is made;
* when a robot enters a state from which the sensor values would let it go nowhere (the
  assumptions say what the environment does *after* the robot is somewhere: "if you were in porch
  then do not hazardous_item"), a sensor is changed at once, as the assumptions ask.

Sensors that another robot drives (a team's links) are left to it.

What it did is kept as a scenario timeline (:meth:`GeneratedEnvironment.scenario`), which
``fprimepy demo`` writes beside the run so the same run can be replayed with ``--scenario``.
"""

from __future__ import annotations

import math
import random
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import Any, Protocol

import yaml

from fprimepy.components.mission.strategy import matching_successors
from fprimepy.logic import Strategy
from fprimepy.maps import Decomposition
from fprimepy.sim.scenario import RobotSetup, Scenario, Step

__all__ = (
    "CROSSING",
    "DEFAULT_DURATION",
    "GeneratedEnvironment",
    "RobotStrategy",
    "generated_scenario",
    "scenario_yaml",
)

#: seconds simulated when neither a scenario nor ``--duration`` says
DEFAULT_DURATION = 60.0
#: a generated robot crosses its map (the diagonal) in about this many seconds
CROSSING = 12.0
_MIN_SPEED = 20.0  # RobotSetup's default


class RobotStrategy(Protocol):
    """What the generated environment needs to know of a robot (a :class:`~fprimepy.sim.Robot`)."""

    @property
    def title(self) -> str: ...

    @property
    def sensors(self) -> tuple[str, ...]: ...

    @property
    def automaton(self) -> Strategy: ...

    @property
    def decomposition(self) -> Decomposition: ...


def _speed(decomposition: Decomposition) -> float:
    xs = [c for p in decomposition.pieces for c in (p.polygon.bounds[0], p.polygon.bounds[2])]
    ys = [c for p in decomposition.pieces for c in (p.polygon.bounds[1], p.polygon.bounds[3])]
    diagonal = math.hypot(max(xs) - min(xs), max(ys) - min(ys)) if xs else 0.0
    return round(max(_MIN_SPEED, diagonal / CROSSING), 1)


def generated_scenario(robots: Sequence[RobotStrategy], duration: float | None) -> Scenario:
    """The scenario of a generated environment: one ground robot per mission, no timeline."""
    return Scenario(
        duration=duration if duration is not None else DEFAULT_DURATION,
        robots={
            r.title: RobotSetup(vehicle="ground", speed=_speed(r.decomposition)) for r in robots
        },
        source="<generated environment>",
    )


class GeneratedEnvironment:
    """Changes one sensor now and then, among the changes the robots' strategies accept.

    ``driven`` are sensors set by another robot (a team's links): they are never changed here.
    The simulator tells it each robot's state (:meth:`observe`) and asks it at each of its
    :attr:`times` which sensor to change (:meth:`choose`).
    """

    def __init__(
        self,
        robots: Sequence[RobotStrategy],
        *,
        duration: float,
        seed: int = 0,
        driven: Iterable[str] = (),
    ) -> None:
        self.seed = seed
        self.duration = duration
        self.robots = list(robots)
        skip = set(driven)
        self.sensors = tuple(
            dict.fromkeys(s for r in self.robots for s in r.sensors if s not in skip)
        )
        self.sensed: dict[str, bool] = dict.fromkeys(
            (s for r in self.robots for s in r.sensors), False
        )
        self.rng = random.Random(seed)
        gap = duration / 8
        times: list[float] = []
        t = gap * self.rng.uniform(0.5, 1.5)
        while t < duration and self.sensors:
            times.append(round(t, 1))
            t += gap * self.rng.uniform(0.5, 1.5)
        self.times = tuple(times)
        self.current: dict[str, int] = {}
        self.steps: list[Step] = []

    def observe(self, title: str, state: int) -> None:
        """Robot ``title`` is now in state ``state`` (its ``SHOW_TRANSITION``)."""
        self.current[title] = state

    @staticmethod
    def continues(aut: Strategy, state: int, sensed: Mapping[str, bool]) -> bool:
        """Whether, with these sensor values, the robot in ``state`` has a next state, and each
        next state it may pick has one too (so it does not arrive where the values that made it
        go there are against the assumptions: "if you were in porch then do not ...")."""
        nexts = matching_successors(aut, state, sensed)
        return bool(nexts) and all(matching_successors(aut, n, sensed) for n in nexts)

    def accepted(
        self, sensor: str, value: bool, heading: Mapping[str, int | None] | None = None
    ) -> bool:
        """Whether every robot sensing ``sensor`` goes on after the change (:meth:`continues`),
        from its state and from the state it is heading for (``heading``: title -> state)."""
        after = {**self.sensed, sensor: value}
        for robot in self.robots:
            if sensor not in robot.sensors:
                continue
            state = self.current.get(robot.title)
            if state is None:
                return False  # not started yet: its first state depends on the sensed values
            sensed = {s: after[s] for s in robot.sensors}
            target = (heading or {}).get(robot.title)
            for sid in (state,) if target is None else (state, target):
                if not self.continues(robot.automaton, sid, sensed):
                    return False
        return True

    def _change(self, t: float, allowed: Sequence[tuple[str, bool]]) -> Step | None:
        if not allowed:
            return None
        sensor, value = self.rng.choice(list(allowed))
        self.sensed[sensor] = value
        step = Step(round(t, 3), ((sensor, value),))
        self.steps.append(step)
        return step

    def choose(self, t: float, heading: Mapping[str, int | None] | None = None) -> Step | None:
        """The change to make at time ``t`` (one sensor), or ``None`` when none is accepted."""
        flips = [(s, not self.sensed[s]) for s in self.sensors]
        return self._change(t, [(s, v) for s, v in flips if self.accepted(s, v, heading)])

    def repair(self, t: float, title: str) -> Step | None:
        """The change to make now that robot ``title`` entered a new state, when the sensor values
        would not let it go on from there (the environment keeps its assumptions: "if you were
        in porch then do not hazardous_item"); ``None`` when they do, or nothing helps."""
        robot = next((r for r in self.robots if r.title == title), None)
        state = self.current.get(title)
        if robot is None or state is None:
            return None
        sensed = {s: self.sensed[s] for s in robot.sensors}
        if self.continues(robot.automaton, state, sensed):
            return None
        flips = [(s, not self.sensed[s]) for s in self.sensors if s in robot.sensors]
        return self._change(t, [(s, v) for s, v in flips if self.accepted(s, v)])

    def scenario(self, base: Scenario) -> Scenario:
        """``base`` with the timeline this environment played."""
        return replace(base, timeline=tuple(sorted(self.steps, key=lambda s: s.at)))


def scenario_yaml(scenario: Scenario, seed: int) -> str:
    """A scenario as the YAML of a scenario file (``fprimepy demo --scenario`` replays it)."""
    data: dict[str, Any] = {
        "duration": scenario.duration,
        "robots": {
            title: {"vehicle": setup.vehicle, "speed": setup.speed}
            for title, setup in scenario.robots.items()
        },
        "timeline": [{"at": step.at, "set": dict(step.set)} for step in scenario.timeline],
    }
    head = (
        f"# The environment fprimepy demo generated (seed {seed}): each sensor changed now and\n"
        "# then, only as the strategy accepts. Replay the run with --scenario THIS_FILE.\n"
    )
    return head + yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
