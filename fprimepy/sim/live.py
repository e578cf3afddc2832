"""The built-in simulator inside ``fprimepy run``: on each node of a distributed team, or in one process.

``fprimepy generate TEAM -d DIR --nodes`` writes ``DIR/distributed.yaml`` with every robot's Start,
Move and action components replaced by the simulator's (``fprimepy.components.sim``, as ``fprimepy demo``
does; ``--real-world`` keeps the generated ones, your code) and copies the scenario to
``DIR/scenario.yaml``. When ``fprimepy run`` builds such a deployment (``--node NAME``, or all of it
in one process), :func:`live_simulation`

* gives the simulated components it runs their world: the vehicles of this node's robots, set up as
  the scenario says and placed where their strategies start (each node simulates only its own
  robots; the others move on their own nodes and their events arrive over the transport);
* lets the node that runs ``envManager`` (the ground node) play the scenario's timeline
  (:meth:`LiveSimulation.play`): each step's sensors are set through ``envManager.SET_ENV`` at its
  time, counted from the deployment's start (on a ground node: once its peers are present, the
  moment ``--autostart`` counts from too), as a ground operator would; at the scenario's
  ``duration`` the robots are paused (``simManager.PAUSE``, the log's ``STOP_RECV``) and the run
  ends, as the demo's does.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Collection
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fprimepy.core.fw import CmdResponse
from fprimepy.errors import InputError, Location
from fprimepy.sim.runner import (
    Robot,
    build_world,
    check_scenario,
    mission_robots,
    robot_overrides,
    robots_of,
)
from fprimepy.sim.scenario import Scenario, load_scenario
from fprimepy.sim.world import World

if TYPE_CHECKING:
    from fprimepy.topology import Deployment
    from fprimepy.topology.build import Topology

__all__ = ("SCENARIO", "LiveSimulation", "live_simulation", "simulated_instances")

SCENARIO = "scenario.yaml"
"""The scenario's name in a deployment folder (``fprimepy generate --nodes`` copies it there)."""
ENV_MANAGER, SIM_MANAGER = "envManager", "simManager"


def simulated_instances(
    topology: Topology, instances: Collection[str] | None = None
) -> dict[str, str]:
    """The instances (of ``instances``, default all) whose class takes a simulated ``world``, each
    with the robot it belongs to (its init's ``vehicle`` or ``mission``).

    Raises:
        InputError: a simulated component whose init names no robot.
    """
    result: dict[str, str] = {}
    for name, ispec in topology.spec.instances.items():
        if instances is not None and name not in instances:
            continue
        if "world" not in inspect.signature(topology.classes[name].__init__).parameters:
            continue
        robot = ispec.init.get("vehicle") or ispec.init.get("mission")
        if not isinstance(robot, str) or not robot:
            raise InputError(
                f"instance {name}: a component of the simulator needs the robot it drives "
                "('mission: TITLE' in its init)",
                Location(topology.source),
            )
        result[name] = robot
    return result


@dataclass
class LiveSimulation:
    """What the simulator adds to one node's deployment."""

    scenario: Scenario
    source: Path | None
    """The scenario file (``None``: the simulator's defaults, no timeline)."""
    world: World | None
    """The world of this node's robots (``None`` when it runs none)."""
    robots: list[Robot] = field(default_factory=list)
    overrides: dict[str, dict[str, Any]] = field(default_factory=dict)
    plays: bool = False
    """Whether this node plays the scenario's timeline (it runs ``envManager``)."""

    def describe(self) -> list[str]:
        """One line for each thing the simulator does on this node."""
        lines = []
        if self.robots:
            where = f" (scenario {self.source})" if self.source is not None else ""
            lines.append(
                "simulator: "
                + ", ".join(r.title for r in self.robots)
                + f" in the built-in simulator{where}"
            )
        if self.plays:
            steps = len(self.scenario.timeline)
            lines.append(
                f"scenario {self.source}: {steps} environment change(s) at their times from this "
                f"deployment's start; at {self.scenario.duration:g} s the robots pause and the run "
                "ends (--no-timeline: do not play it)"
            )
        return lines

    async def play(
        self, deployment: Deployment, log: Callable[[str], None] = lambda _: None
    ) -> None:
        """Play the timeline on ``deployment`` (which runs ``envManager``), then end the run."""
        clock = deployment.clock
        start = clock.now()
        scenario = self.scenario
        for step in scenario.timeline:
            if step.at > scenario.duration:
                break  # the timeline is in time order
            await clock.sleep_until(start + step.at)
            for sensor, value in step.set:
                response = await deployment.command(f"{ENV_MANAGER}.SET_ENV", [sensor, value])
                if response != CmdResponse.OK:
                    log(f"scenario: SET_ENV {sensor} {value} answered {response.name}")
        await clock.sleep_until(start + scenario.duration)
        if SIM_MANAGER in deployment.instances:
            await deployment.command(f"{SIM_MANAGER}.PAUSE")
        await clock.sleep(0.5)  # the robots' STOP_RECV reach this node's log
        log(f"scenario: ended ({scenario.duration:g} s after the deployment started)")
        deployment.stop()


def live_simulation(
    topology: Topology,
    *,
    instances: Collection[str] | None = None,
    scenario: Path | None = None,
    out: Path | None = None,
    timeline: bool = True,
) -> LiveSimulation | None:
    """The simulator's part of running ``topology`` (only ``instances`` of it, on a node), or
    ``None`` when it has none: no simulated component here and no scenario to play.

    ``scenario`` is the scenario file (default: ``scenario.yaml`` beside the topology, if there);
    photos and other pictures go to ``out/photos`` (default: the topology's folder).

    Raises:
        InputError: a missing or bad scenario, a topology that is not a generated deployment.
    """
    local = simulated_instances(topology, instances)
    folder = Path(topology.source).resolve().parent
    if scenario is not None and not scenario.is_file():
        raise InputError(f"--scenario: no scenario file {scenario}", Location(str(scenario)))
    path = scenario if scenario is not None else folder / SCENARIO
    source = path if path.is_file() else None
    runs_env = ENV_MANAGER in (instances if instances is not None else topology.spec.instances)
    plays = timeline and runs_env and source is not None
    if not local and not plays:
        return None
    plan = load_scenario(source) if source is not None else Scenario()
    check_scenario(plan, mission_robots(folder))
    robots = robots_of(folder, set(local.values())) if local else []
    missing = sorted(set(local.values()) - {r.title for r in robots})
    if missing:
        raise InputError(
            f"simulated component(s) of robot {missing[0]!r}, which is not a mission of {folder}",
            Location(topology.source),
        )
    world = build_world(robots, plan, out or folder) if robots else None
    overrides: dict[str, dict[str, Any]] = {}
    if world is not None:
        for name, title in local.items():
            overrides[name] = {"world": world, "vehicle": title}
        for robot in robots:
            for name, values in robot_overrides(robot, plan.robot(robot.title), world).items():
                if name in local:
                    overrides[name] = values
    return LiveSimulation(plan, source, world, robots, overrides, plays)
