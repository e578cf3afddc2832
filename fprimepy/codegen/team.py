"""Teams: several robots' missions in one deployment, and the collaboration between them.

A team file names the missions and declares which proposition of one robot drives a sensor of
another (the thesis's future work 1). The generator makes the ports and connections, so no glue is
written by hand::

    name: rescue
    missions:
      - {spec: ../rescap/rescap.yaml, title: ResCap}
      - {spec: ../rescar/rescar.yaml, title: ResCar}
    links:
      # a wake-up that carries a value: ResCar learns where ResCap is
      - {from: ResCap.take_photo, to: ResCar.find_casualty, value: region}
      # a plain wake-up, sent when the action finishes
      - {from: ResCar.any_region, when: finished, to: ResCap.ground_casualty, set: false}

``when: change`` (the default) sends every change of the proposition; ``when: finished`` sends
``set`` when the action finishes. (The key is not ``on``: YAML reads ``on`` as ``true``.)
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fprimepy.codegen.generate import GenerationResult, generate, write_shared
from fprimepy.errors import InputError, Location
from fprimepy.formats.manifest import Manifest
from fprimepy.pipeline import StrategyKind, load_project
from fprimepy.topology.yamlsource import load_yaml, location_of

__all__ = ("TeamMission", "generate_team", "is_team_file", "load_team")

MAX_SIGNALS = 4


@dataclass(frozen=True)
class TeamMission:
    spec: Path
    title: str | None


def is_team_file(path: Path) -> bool:
    """True for a YAML file with a ``missions`` list (a single mission's project has none)."""
    if path.suffix not in (".yaml", ".yml"):
        return False
    try:
        data = load_yaml(path)
    except InputError:
        return False
    return isinstance(data, dict) and "missions" in data


def load_team(path: Path) -> tuple[list[TeamMission], list[dict[str, Any]], Any]:
    """The missions and the raw links of a team file (links are checked by :func:`generate_team`)."""
    raw = load_yaml(path)
    source = str(path)
    missions_raw = raw.get("missions") if isinstance(raw, dict) else None
    if not isinstance(missions_raw, list) or not missions_raw:
        raise InputError("a team file needs a non-empty 'missions' list", Location(source, 1, 1))
    missions = []
    for i, m in enumerate(missions_raw):
        if not isinstance(m, dict) or "spec" not in m:
            raise InputError(
                "each mission needs a 'spec' (its project file)",
                location_of(source, raw, ("missions", i)),
            )
        missions.append(TeamMission((path.parent / str(m["spec"])).resolve(), m.get("title")))
    links = raw.get("links", []) or []
    if not isinstance(links, list):
        raise InputError("'links' must be a list", location_of(source, raw, ("links",)))
    return missions, links, raw


def _split(text: Any, what: str, where: Location) -> tuple[str, str]:
    if not isinstance(text, str) or text.count(".") != 1:
        raise InputError(f"{what} must be 'Robot.proposition', not {text!r}", where)
    robot, prop = text.split(".")
    return robot, prop


def _hint(name: str, known: list[str]) -> str:
    close = difflib.get_close_matches(name, known, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def generate_team(
    path: Path,
    folder: Path,
    *,
    autostart: float | None = None,
    verify: bool = True,
    log: Callable[[str], None] = lambda _: None,
    strategy: StrategyKind = "auto",
) -> list[GenerationResult]:
    """Generate every mission of a team file into ``folder`` and connect them as its links say
    (``strategy``: each mission's kind, as :func:`~fprimepy.codegen.generate`'s).

    Raises:
        InputError: a bad team file or link (file:line), or any error of :func:`generate`.
    """
    missions, links, raw = load_team(path)
    source = str(path)
    projects = [load_project(m.spec) for m in missions]
    results = []
    titles: dict[str, Any] = {}
    for i, mission in enumerate(missions):
        result = generate(
            mission.spec,
            folder,
            mode="overwrite" if i == 0 else "append",
            title=mission.title,
            autostart=autostart,
            verify=verify,
            log=log,
            strategy=strategy,
        )
        results.append(result)
    manifest = Manifest.read(folder)
    assert manifest is not None
    for entry, project in zip(manifest.missions, projects, strict=True):
        titles[entry.title] = project
    checked = []
    sent: dict[str, int] = {}
    for i, link in enumerate(links):
        where = location_of(source, raw, ("links", i))
        if not isinstance(link, dict):
            raise InputError("a link is a mapping with 'from' and 'to'", where)
        a, prop = _split(link.get("from"), "from", where)
        b, sensor = _split(link.get("to"), "to", where)
        for robot in (a, b):
            if robot not in titles:
                raise InputError(f"unknown robot {robot!r}{_hint(robot, list(titles))}", where)
        outputs = [*titles[a].action_names, *titles[a].customs]
        if prop not in outputs:
            raise InputError(
                f"{a} has no action or custom proposition {prop!r}{_hint(prop, outputs)}", where
            )
        if sensor not in titles[b].sensors:
            raise InputError(
                f"{b} has no sensor {sensor!r}{_hint(sensor, list(titles[b].sensors))}", where
            )
        unknown = [str(k) for k in link if k not in ("from", "to", "when", "value", "set")]
        if unknown:
            hint = " ('on' is read by YAML as true: write 'when')" if "True" in unknown else ""
            raise InputError(f"unknown key {unknown[0]!r} in a link{hint}", where)
        on = link.get("when", "change")
        if on not in ("change", "finished"):
            raise InputError(f"'when' must be 'change' or 'finished', not {on!r}", where)
        if on == "finished" and prop not in titles[a].action_names:
            raise InputError(
                f"'when: finished' needs an action, and {prop!r} is a custom proposition", where
            )
        value = link.get("value")
        if value not in (None, "region"):
            raise InputError(
                f"'value' can only be 'region' (a wake-up carrying the robot's region), not {value!r}",
                where,
            )
        index = sent.get(a, 0)
        if index >= MAX_SIGNALS:
            raise InputError(f"{a} sends more than {MAX_SIGNALS} signals", where)
        sent[a] = index + 1
        checked.append(
            {
                "from_mission": a,
                "proposition": prop,
                "to_mission": b,
                "sensor": sensor,
                "index": index,
                "with_region": value == "region",
                "on": on,
                "value": bool(link.get("set", True)),
            }
        )
    manifest.links = checked
    write_shared(folder, manifest)
    log(f"team {raw.get('name', path.stem)}: {len(missions)} robots, {len(checked)} link(s)")
    return results
