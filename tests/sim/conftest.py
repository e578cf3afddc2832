"""Each demonstration is run once per test session (real synthesis, generation and simulation)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from fprimepy.core.fw import EventRecord
from fprimepy.demos import run_demo
from fprimepy.sim import SimulationResult

_STATE = re.compile(
    r"State #(\d+) === @Sensor: (.*); @Action: (.*); @Customs: (.*); @Region: (\w+)(?:\((.*)\))?\.$"
)


@dataclass(frozen=True)
class State:
    """A parsed SHOW_TRANSITION: when, which robot, the state, its flags and its piece."""

    t: float
    instance: str
    id: int
    flags: dict[str, bool]
    piece: str
    regions: tuple[str, ...]


def states(result: SimulationResult, instance: str) -> list[State]:
    found = []
    for e in result.events_named("SHOW_TRANSITION", instance):
        m = _STATE.search(e.text)
        assert m is not None, e.text
        flags = {}
        for part in (m.group(2), m.group(3), m.group(4)):
            for item in part.split():
                name, value = item[:-3], item[-2]
                flags[name] = value == "1"
        regions = tuple(m.group(6).split(",")) if m.group(6) else ()
        found.append(State(float(e.time), instance, int(m.group(1)), flags, m.group(5), regions))
    return found


def first(events: list[EventRecord], name: str, text: str = "", after: float = -1.0) -> EventRecord:
    """The first event called ``name`` whose text contains ``text``, after time ``after``."""
    for e in events:
        if e.name == name and text in e.text and float(e.time) > after:
            return e
    raise AssertionError(f"no {name} event with {text!r} after {after}")


@dataclass
class Run:
    result: SimulationResult
    out: Path


def _run(tmp_path_factory: pytest.TempPathFactory, name: str, *, trajectories: bool) -> Run:
    out = tmp_path_factory.mktemp(name)
    return Run(run_demo(name, out, gif=False, strategy=False, trajectories=trajectories), out)


@pytest.fixture(scope="session")
def rescap(tmp_path_factory: pytest.TempPathFactory) -> Run:
    return _run(tmp_path_factory, "rescap", trajectories=False)


@pytest.fixture(scope="session")
def rescue(tmp_path_factory: pytest.TempPathFactory) -> Run:
    return _run(tmp_path_factory, "rescap-rescar", trajectories=True)


@pytest.fixture(scope="session")
def alarm(tmp_path_factory: pytest.TempPathFactory) -> Run:
    return _run(tmp_path_factory, "alarm", trajectories=False)


@pytest.fixture(scope="session")
def landmine(tmp_path_factory: pytest.TempPathFactory) -> Run:
    return _run(tmp_path_factory, "landmine", trajectories=False)
