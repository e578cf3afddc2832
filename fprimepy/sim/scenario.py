"""Scenario files: how long to simulate, the robots' vehicles, and the environment's timeline.

::

    duration: 100                      # seconds of simulated time
    robots:
      ResCap:
        vehicle: quadrotor             # or: ground
        speed: 40                      # map units per second
        altitude: 20                   # cruise altitude (quadrotor)
        avoid: [nofly]                 # regions its routes never enter
        actions:                       # what each action does (components/sim/actions.py)
          attack: {do: descend, altitude: 5}
          attack_over: climb
          take_photo: photo
    timeline:
      - {at: 30, set: {enemy: true}}
      - {at: 45, set: {enemy: false}}

A file that is only a list is a timeline. Each step's sensors are set through the deployment's
``envManager.SET_ENV`` at time ``at``, as a ground operator would.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.topology.yamlsource import load_yaml, location_of

__all__ = ("VEHICLES", "RobotSetup", "Scenario", "Step", "load_scenario", "parse_scenario")

VEHICLES = ("quadrotor", "ground")
_ROBOT_KEYS = ("vehicle", "speed", "altitude", "climb_rate", "avoid", "stay_time", "actions")


@dataclass(frozen=True)
class Step:
    """At time ``at``, set these sensors."""

    at: float
    set: tuple[tuple[str, bool], ...]
    line: int | None = None


@dataclass(frozen=True)
class RobotSetup:
    """One robot's vehicle and the behaviour of its actions."""

    vehicle: str = "ground"
    speed: float = 20.0
    altitude: float = 20.0
    climb_rate: float = 2.5
    avoid: tuple[str, ...] = ()
    stay_time: float = 2.0
    actions: Mapping[str, Any] = field(default_factory=dict)
    #: the line of the scenario file that sets the robot up, for error messages
    line: int | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Scenario:
    duration: float = 60.0
    robots: Mapping[str, RobotSetup] = field(default_factory=dict)
    timeline: tuple[Step, ...] = ()
    source: str | None = None

    def robot(self, title: str) -> RobotSetup:
        return self.robots.get(title, RobotSetup())

    def sensors(self) -> set[str]:
        return {name for step in self.timeline for name, _ in step.set}


def _number(value: Any, what: str, where: Location, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{what} must be a number, not {value!r}", where)
    if value < 0 or (positive and value == 0):
        raise InputError(
            f"{what} must be {'positive' if positive else 'at least 0'}, not {value}", where
        )
    return float(value)


def _robot(title: str, raw: Any, source: str, data: Any) -> RobotSetup:
    where = location_of(source, data, ("robots", title))
    if not isinstance(raw, dict):
        raise InputError(f"robot {title}: a mapping of {', '.join(_ROBOT_KEYS)} is expected", where)
    for key in raw:
        if key not in _ROBOT_KEYS:
            import difflib

            close = difflib.get_close_matches(str(key), _ROBOT_KEYS, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(
                f"robot {title}: unknown key {key!r}{hint}",
                location_of(source, data, ("robots", title, key)),
            )
    vehicle = raw.get("vehicle", "ground")
    if vehicle not in VEHICLES:
        raise InputError(
            f"robot {title}: vehicle must be one of {', '.join(VEHICLES)}, not {vehicle!r}",
            location_of(source, data, ("robots", title, "vehicle")),
        )
    numbers = {}
    for key, default, positive in (
        ("speed", 20.0, True),
        ("altitude", 20.0, True),
        ("climb_rate", 2.5, True),
        ("stay_time", 2.0, False),
    ):
        if key in raw:
            numbers[key] = _number(
                raw[key],
                f"robot {title}: {key}",
                location_of(source, data, ("robots", title, key)),
                positive=positive,
            )
        else:
            numbers[key] = default
    avoid = raw.get("avoid", []) or []
    if not isinstance(avoid, list) or not all(isinstance(a, str) for a in avoid):
        raise InputError(
            f"robot {title}: avoid must be a list of region names",
            location_of(source, data, ("robots", title, "avoid")),
        )
    actions = raw.get("actions", {}) or {}
    if not isinstance(actions, dict):
        raise InputError(
            f"robot {title}: actions must map action names to behaviours",
            location_of(source, data, ("robots", title, "actions")),
        )
    return RobotSetup(
        vehicle=str(vehicle), avoid=tuple(avoid), actions=dict(actions), line=where.line, **numbers
    )


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    """A scenario from parsed YAML (a mapping, or a bare timeline list).

    Raises:
        InputError: with the file and line of the first problem.
    """
    if isinstance(data, list):
        data_map: Any = {"timeline": data}
        timeline_path: tuple[int | str, ...] = ()
    elif isinstance(data, dict):
        data_map = data
        timeline_path = ("timeline",)
        for key in data:
            if key not in ("duration", "robots", "timeline"):
                raise InputError(
                    f"unknown key {key!r} (a scenario has duration, robots, timeline)",
                    location_of(source, data, (key,)),
                )
    elif data is None:
        return Scenario(source=source)
    else:
        raise InputError(
            "a scenario is a mapping (duration, robots, timeline) or a timeline list",
            Location(source, 1, 1),
        )
    duration = _number(
        data_map.get("duration", 60.0),
        "duration",
        location_of(source, data, ("duration",)),
        positive=True,
    )
    robots_raw = data_map.get("robots", {}) or {}
    if not isinstance(robots_raw, dict):
        raise InputError(
            "robots must map robot names to their vehicles", location_of(source, data, ("robots",))
        )
    robots = {str(t): _robot(str(t), r, source, data) for t, r in robots_raw.items()}
    steps = []
    raw_steps = data_map.get("timeline", []) or []
    if not isinstance(raw_steps, list):
        raise InputError(
            "timeline must be a list of {at: SECONDS, set: {sensor: value}}",
            location_of(source, data, timeline_path),
        )
    for i, raw in enumerate(raw_steps):
        where = location_of(source, data, (*timeline_path, i))
        if not isinstance(raw, dict) or "at" not in raw or "set" not in raw:
            raise InputError("a timeline step is {at: SECONDS, set: {sensor: true|false}}", where)
        extra = [str(k) for k in raw if k not in ("at", "set")]
        if extra:
            raise InputError(
                f"unknown key {extra[0]!r} in a timeline step (it has at and set)", where
            )
        at = _number(raw["at"], "at", where)
        if not isinstance(raw["set"], dict) or not raw["set"]:
            raise InputError("set must map sensor names to true or false", where)
        values = []
        for name, value in raw["set"].items():
            if not isinstance(value, bool):
                raise InputError(
                    f"sensor {name}: the value must be true or false, not {value!r}", where
                )
            values.append((str(name), value))
        steps.append(Step(at, tuple(values), where.line))
    steps.sort(key=lambda s: s.at)
    return Scenario(duration, robots, tuple(steps), source)


def load_scenario(path: Path | str) -> Scenario:
    """Read a scenario file.

    Raises:
        InputError: a malformed file, with its line.
    """
    return parse_scenario(load_yaml(path), str(path))
