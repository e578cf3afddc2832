"""Running a generated deployment in the built-in simulator.

:func:`prepare` reads a deployment made by ``fprimepy generate`` (its manifest, each mission's
configuration and strategy), builds the :class:`~fprimepy.sim.World` with one vehicle per robot at
the place its strategy starts, and writes ``simulation.yaml`` beside ``topology.yaml``: the same
topology with the Start, Move and action components replaced by the simulator's
(``fprimepy.components.sim``) and one stepping component ``<robot>Sim`` per robot. The world reaches the
components as init arguments (``Deployment(overrides=...)``). The pieces are public for the nodes of
a distributed deployment (:mod:`fprimepy.sim.live`): :func:`use_simulator` swaps the classes in a
topology's data, :func:`build_world` and :func:`robot_overrides` give the components their world.

:func:`simulate` runs it on the virtual clock (as fast as the machine allows, in event order),
applies the scenario's timeline through ``envManager.SET_ENV`` (or, for a mission without a
scenario, the changes a :class:`~fprimepy.sim.environment.GeneratedEnvironment` makes, see
:func:`generated_environment`), pauses the robots at the end (``simManager.PAUSE``, the log's
``STOP_RECV``), and draws the pictures: the strategy's with its regions and goals named.
"""

from __future__ import annotations

import asyncio
import json
import time
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fprimepy.components.mission.strategy import initial_state
from fprimepy.core.fw import EventRecord
from fprimepy.errors import InputError, Location
from fprimepy.files import write_atomic
from fprimepy.formats import read_strategy
from fprimepy.formats.manifest import Manifest
from fprimepy.logic import PlaceNames, Strategy, SymbolicAutomaton
from fprimepy.maps import Decomposition
from fprimepy.pipeline import mission_map
from fprimepy.reading import YamlLoader, read_json, read_text
from fprimepy.sim.environment import GeneratedEnvironment, generated_scenario, scenario_yaml
from fprimepy.sim.scenario import RobotSetup, Scenario, Step
from fprimepy.sim.vehicles import GroundVehicle, Quadrotor, Vehicle
from fprimepy.sim.world import EnvChange, World

__all__ = (
    "DEFAULT_BEHAVIOURS",
    "Robot",
    "RobotInfo",
    "Simulation",
    "SimulationResult",
    "build_world",
    "check_scenario",
    "generated_environment",
    "mission_robots",
    "prepare",
    "robot_overrides",
    "robots_of",
    "simulate",
    "use_simulator",
)

#: what an action does in the simulator when the scenario does not say (by action name)
DEFAULT_BEHAVIOURS: dict[str, Any] = {
    "attack": {"do": "descend", "altitude": 5.0},
    "attack_over": "climb",
    "take_photo": "photo",
    "any_region": "fetch",
    "alarm": "alarm",
}
_KIND_CLASS = {
    "sync": "fprimepy.components.sim.SimSyncAction",
    "async_interruptible": "fprimepy.components.sim.SimInterruptibleAction",
    "async_uninterruptible": "fprimepy.components.sim.SimUninterruptibleAction",
}
#: events marked on the map where the robot was when they happened
_MARKED = {
    "ENV_UPDATE": "env",
    "ACTIONFINISHED": "done",
    "SIGNAL_SENT": "signal",
    "STARTFINISHED": "start",
}


@dataclass(frozen=True)
class RobotInfo:
    """What a generated deployment's manifest and configuration say about one robot."""

    name: str  # the mission's package, e.g. rescap
    title: str  # as in the log, e.g. ResCap
    sensors: tuple[str, ...]
    actions: tuple[tuple[str, str], ...]  # (name, kind)

    @property
    def prefix(self) -> str:
        return self.title[0].lower() + self.title[1:]


@dataclass(frozen=True)
class Robot(RobotInfo):
    """One robot of a generated deployment, with its map and strategy (for the simulator)."""

    decomposition: Decomposition
    automaton: Strategy
    initial_piece: str
    #: the sentence of each system goal, by the strategy's rank (for the strategy picture)
    goals: tuple[str, ...] = ()

    @property
    def places(self) -> PlaceNames:
        """The region names of the map's pieces (``porch``, ``left (p1)``)."""
        return PlaceNames(self.decomposition.mapping)


def _manifest(folder: Path) -> Manifest:
    manifest = Manifest.read(folder)
    if manifest is None or not manifest.missions:
        raise InputError(
            f"{folder} is not a generated deployment (run fprimepy generate)", Location(str(folder))
        )
    return manifest


def mission_robots(folder: Path) -> list[RobotInfo]:
    """The robots of the deployment in ``folder`` as its files say (nothing is compiled).

    Raises:
        InputError: if ``folder`` is not a generated deployment.
    """
    robots = []
    for entry in _manifest(folder).missions:
        path = folder / entry.name / "config" / "mission.json"
        config = read_json(path, what="mission configuration")
        robots.append(
            RobotInfo(
                entry.name,
                entry.title,
                tuple(config["sensors"]),
                tuple((a, config["kinds"][a]) for a in config["actions"]),
            )
        )
    return robots


def robots_of(folder: Path, titles: Collection[str] | None = None) -> list[Robot]:
    """The robots of the deployment in ``folder`` (only those named ``titles``), in the
    manifest's order.

    Raises:
        InputError: if ``folder`` is not a generated deployment, or a mission has no map.
    """
    manifest = _manifest(folder)
    robots = []
    for entry in manifest.missions:
        if titles is not None and entry.title not in titles:
            continue
        config_dir = folder / entry.name / "config"
        config = read_json(config_dir / "mission.json", what="mission configuration")
        # the deployment's own copy of the specification, so that the map matches the strategy
        copy = config_dir / Path(entry.spec).name
        mission = mission_map(copy if copy.is_file() else Path(entry.spec))
        decomposition = mission.decomposition
        if decomposition is None:
            raise InputError(
                f"mission {entry.title} has no map; the simulator needs one", Location(entry.spec)
            )
        aut = read_strategy(
            config_dir.parent / config.get("strategy", "config/strategy.json"),
            env_vars=config["sensors"],
        )
        first = initial_state(aut, dict.fromkeys(config["sensors"], False))
        piece = aut.region(first) if first is not None else None
        if piece is None:
            raise InputError(
                f"mission {entry.title}: the strategy has no initial state in a region",
                Location(entry.spec),
            )
        robots.append(
            Robot(
                entry.name,
                entry.title,
                tuple(config["sensors"]),
                tuple((a, config["kinds"][a]) for a in config["actions"]),
                decomposition,
                aut,
                piece,
                mission.goals,
            )
        )
    return robots


@dataclass
class Simulation:
    """A deployment ready to run in the simulator."""

    folder: Path
    topology_path: Path
    world: World
    robots: list[Robot]
    overrides: dict[str, dict[str, Any]]
    scenario: Scenario
    #: changes the sensors instead of the scenario's timeline (a mission without a scenario)
    environment: GeneratedEnvironment | None = None


def _vehicle(robot: Robot, setup: RobotSetup, scenario: Scenario) -> Vehicle:
    for region in setup.avoid:
        if region not in robot.decomposition.mapping:
            import difflib

            close = difflib.get_close_matches(region, list(robot.decomposition.mapping), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(
                f"robot {robot.title}: unknown region {region!r} to avoid{hint}",
                Location(scenario.source, setup.line),
            )
    start = robot.decomposition.piece(robot.initial_piece).point
    if setup.vehicle == "quadrotor":
        return Quadrotor(
            robot.title,
            robot.decomposition,
            start=start,
            speed=setup.speed,
            avoid=setup.avoid,
            altitude=setup.altitude,
            climb_rate=setup.climb_rate,
        )
    return GroundVehicle(
        robot.title, robot.decomposition, start=start, speed=setup.speed, avoid=setup.avoid
    )


def check_scenario(scenario: Scenario, robots: Sequence[RobotInfo]) -> None:
    """Refuse a scenario that names robots, sensors or actions the deployment does not have.

    Raises:
        InputError: with the scenario's file and line.
    """
    import difflib

    titles = [r.title for r in robots]
    for title in scenario.robots:
        if title not in titles:
            close = difflib.get_close_matches(title, titles, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(
                f"unknown robot {title!r} in the scenario{hint}",
                Location(scenario.source, scenario.robots[title].line),
            )
    sensors = sorted({s for r in robots for s in r.sensors})
    for step in scenario.timeline:
        for name, _ in step.set:
            if name not in sensors:
                close = difflib.get_close_matches(name, sensors, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise InputError(
                    f"unknown sensor {name!r}{hint}", Location(scenario.source, step.line)
                )
    for robot in robots:
        known = [a for a, _ in robot.actions]
        for action in scenario.robot(robot.title).actions:
            if action not in known:
                close = difflib.get_close_matches(str(action), known, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise InputError(
                    f"robot {robot.title} has no action {action!r}{hint}",
                    Location(scenario.source, scenario.robot(robot.title).line),
                )


def use_simulator(instances: dict[str, Any], robots: Sequence[RobotInfo]) -> None:
    """Change a generated topology's ``instances`` (its parsed YAML) in place: each robot's Start,
    Move and action components become the simulator's (``fprimepy.components.sim``), and its stepping
    component ``<robot>Sim`` is added. Each keeps its ``init`` (``mission`` names the robot, and so
    the vehicle it drives); the world comes when the deployment is built (:func:`robot_overrides`).
    """
    for robot in robots:
        p = robot.prefix
        instances[f"{p}Start"]["class"] = "fprimepy.components.sim.SimStart"
        instances[f"{p}Move"]["class"] = "fprimepy.components.sim.SimMove"
        for action, kind in robot.actions:
            instances[f"{p}_{action}"]["class"] = _KIND_CLASS[kind]
        base = int(instances[f"{p}Controller"]["base_id"])
        sim: dict[str, Any] = {
            "class": "fprimepy.components.sim.SimRobot",
            "base_id": base + 0x800,
            "init": {"mission": robot.title},
        }
        node = instances[f"{p}Controller"].get("node")
        if node is not None:
            sim["node"] = node
        instances[f"{p}Sim"] = sim


def build_world(robots: Sequence[Robot], scenario: Scenario, out: Path | None) -> World:
    """The world of ``robots``: the first one's map, one vehicle each as the scenario says, placed
    where its strategy starts; photos go to ``out/photos``.

    Raises:
        InputError: a vehicle told to avoid a region its map does not have.
    """
    world = World(robots[0].decomposition, out_dir=out)
    for robot in robots:
        world.add(_vehicle(robot, scenario.robot(robot.title), scenario))
    return world


def robot_overrides(robot: Robot, setup: RobotSetup, world: World) -> dict[str, dict[str, Any]]:
    """The init arguments that give the simulator's components of ``robot`` (as
    :func:`use_simulator` made them) the world, the starting piece and their behaviours."""
    p, common = robot.prefix, {"world": world, "vehicle": robot.title}
    overrides: dict[str, dict[str, Any]] = {
        f"{p}Start": dict(common),
        f"{p}Move": {**common, "region": robot.initial_piece, "stay_time": setup.stay_time},
        f"{p}Sim": dict(common),
    }
    for action, _ in robot.actions:
        spec = setup.actions.get(action, DEFAULT_BEHAVIOURS.get(action, "mark"))
        # the component checks that the behaviour exists and fits the action's kind
        overrides[f"{p}_{action}"] = {**common, "behaviour": spec}
    return overrides


def prepare(
    folder: Path, scenario: Scenario, out: Path, *, environment: GeneratedEnvironment | None = None
) -> Simulation:
    """Build the world and write ``folder/simulation.yaml`` (see the module's text).

    With ``environment`` (see :func:`generated_environment`) the sensors change as it decides,
    not as the scenario's timeline says.

    Raises:
        InputError: a scenario that names unknown robots, sensors, actions or regions. (An unknown
            action behaviour, or one that does not fit the action's kind, is refused when the
            deployment is built, by the action component.)
    """
    robots = robots_of(folder)
    check_scenario(scenario, robots)
    world = build_world(robots, scenario, out)
    # the input is good: now the disk
    out.mkdir(parents=True, exist_ok=True)
    for log in ("events.jsonl", "telemetry.jsonl"):  # the loggers append
        (out / log).unlink(missing_ok=True)
    for old in (out / "photos").glob("*.png") if (out / "photos").is_dir() else ():
        old.unlink()
    raw = yaml.load(read_text(folder / "topology.yaml", what="topology"), Loader=YamlLoader)
    use_simulator(raw["instances"], robots)
    overrides: dict[str, dict[str, Any]] = {}
    for robot in robots:
        overrides.update(robot_overrides(robot, scenario.robot(robot.title), world))
    overrides["eventLogger"] = {"log_dir": str(out)}
    overrides["tlmStore"] = {"log_dir": str(out)}
    text = (
        "# Written by `fprimepy demo`: topology.yaml with the built-in simulator's components.\n"
        "# The simulated world reaches them as init arguments: run it with fprimepy.sim.simulate.\n"
    )
    text += yaml.safe_dump(raw, sort_keys=False, width=120)
    path = folder / "simulation.yaml"
    path.write_text(text, encoding="utf-8")
    return Simulation(folder, path, world, robots, overrides, scenario, environment)


def generated_environment(
    folder: Path, *, seed: int = 0, duration: float | None = None
) -> tuple[Scenario, GeneratedEnvironment]:
    """A scenario and an environment made from the deployment in ``folder`` itself, for a
    mission without a scenario (:mod:`fprimepy.sim.environment`): one ground robot per mission
    where its strategy starts, ``duration`` (default 60 s), one sensor changed now and then from
    ``seed``, only as the strategies accept. Sensors another robot drives are left to it.

    Raises:
        InputError: if ``folder`` is not a generated deployment, or a mission has no map.
    """
    robots = robots_of(folder)
    scenario = generated_scenario(robots, duration)
    driven = {
        str(link.get("sensor"))
        for link in _manifest(folder).links
        if isinstance(link, dict) and link.get("sensor")
    }
    environment = GeneratedEnvironment(robots, duration=scenario.duration, seed=seed, driven=driven)
    return scenario, environment


@dataclass
class SimulationResult:
    """What a run produced: its events, the world's record, the files written, the timings."""

    world: World
    robots: list[Robot]
    events: list[EventRecord] = field(default_factory=list)
    files: dict[str, Path] = field(default_factory=dict)
    simulated: float = 0.0
    wall: float = 0.0

    def events_named(self, name: str, instance: str | None = None) -> list[EventRecord]:
        return [
            e
            for e in self.events
            if e.name == name and (instance is None or e.instance == instance)
        ]


def _robot_of(instance: str, robots: list[Robot]) -> Robot | None:
    best = None
    for robot in robots:
        p = robot.prefix
        own = instance.startswith(p) and (len(instance) == len(p) or not instance[len(p)].islower())
        if own and (best is None or len(p) > len(best.prefix)):
            best = robot
    return best


def _label(record: EventRecord, robot: Robot) -> str:
    """A short text for a mark: ``senses enemy = 1``, ``attack finished``, ``signal ...``."""
    if record.name == "ENV_UPDATE":
        _, sensor, value = record.args
        return f"senses {sensor} = {int(value)}"
    if record.name == "ACTIONFINISHED":
        return f"{record.args[1]} finished"
    if record.name == "SIGNAL_SENT":
        _, name, value, region = record.args
        return f"signal {name} = {int(value)}" + (
            f" ({robot.places.name(region)})" if region else ""
        )
    return record.text.replace(">> ", "").replace(f"[{robot.title}] ", "").rstrip(".")


async def _run(
    sim: Simulation,
    on_event: Callable[[EventRecord], None] | None,
    events: list[EventRecord],
    real_time: bool,
) -> float:
    from fprimepy.core.clock import RealClock, VirtualClock
    from fprimepy.topology import Deployment, load_topology

    topology = load_topology(sim.topology_path)
    clock = RealClock() if real_time else VirtualClock(autojump=True)
    deployment = Deployment(topology, clock=clock, overrides=sim.overrides)
    world, robots = sim.world, sim.robots
    taking_off: set[str] = set()  # robots that started and have not finished their Start
    settled = asyncio.Event()
    settled.set()

    def listen(record: EventRecord) -> None:
        events.append(record)
        robot = _robot_of(record.instance, robots)
        if robot is not None:
            now = clock.now()
            if record.name == "START_RECV":
                taking_off.add(robot.title)
                settled.clear()
            elif record.name == "STARTFINISHED":
                taking_off.discard(robot.title)
                if not taking_off:
                    settled.set()
            if record.name == "ENV_UPDATE":
                _, sensor, value = record.args
                world.env.append(EnvChange(now, robot.title, str(sensor), bool(value)))
            elif record.name == "SHOW_TRANSITION" and sim.environment is not None:
                sim.environment.observe(robot.title, int(record.args[1]))
                # the assumptions ask the environment to change now: a millisecond later, so
                # that the scenario it writes replays it in the same order
                repair = sim.environment.repair(round(now + 0.001, 3), robot.title)
                if repair is not None:
                    deployment.spawn(apply(repair, wait=True), name="generated environment")
            kind = _MARKED.get(record.name)
            if kind is not None:
                world.mark(now, robot.title, kind, _label(record, robot))
        if on_event is not None:
            on_event(record)

    deployment.on_event(listen)

    async def apply(step: Step, *, wait: bool = False) -> None:
        if wait:
            await clock.sleep_until(step.at)
        for sensor, value in step.set:
            for robot in robots:  # known at once to the actions of this very step (a photo)
                if sensor in robot.sensors:
                    world.env.append(EnvChange(clock.now(), robot.title, sensor, value))
            await deployment.command("envManager.SET_ENV", [sensor, value])

    async with deployment.running():
        environment = sim.environment
        if environment is not None:
            for at in environment.times:
                await clock.sleep_until(at)
                chosen = environment.choose(at, _heading(deployment, robots))
                if chosen is not None:
                    await apply(chosen)
        for step in sim.scenario.timeline:
            if step.at > sim.scenario.duration:
                break  # the timeline is in time order
            await clock.sleep_until(step.at)
            await apply(step)
        await clock.sleep_until(sim.scenario.duration)
        # a robot stopped while it takes off would never end its step (the executor waits for its
        # Start, whose task the stop cancels): end only once every started robot is airborne
        await settled.wait()
        await deployment.command("simManager.PAUSE")
        await clock.sleep(0.1)
        return clock.now()


def _heading(deployment: Any, robots: Sequence[Robot]) -> dict[str, int | None]:
    """The state each robot's executor is heading for (its transition in progress), if any."""
    heading: dict[str, int | None] = {}
    for robot in robots:
        try:
            executor = deployment[f"{robot.prefix}Executor"]
        except KeyError:
            continue
        target = getattr(executor, "target", None)
        heading[robot.title] = target if isinstance(target, int) else None
    return heading


def simulate(
    sim: Simulation,
    *,
    on_event: Callable[[EventRecord], None] | None = None,
    trajectories: bool = True,
    gif: bool = True,
    strategy: bool = True,
    frame_step: float = 1.0,
    title: str = "",
    real_time: bool = False,
) -> SimulationResult:
    """Run the simulation to the scenario's end and write its record into the world's folder.

    The clock is virtual (as fast as possible, in event order) unless ``real_time``.

    Always ``events.jsonl`` and ``telemetry.jsonl`` (the loggers') and ``trajectories.json``
    (every sample); with
    ``trajectories`` the trajectory plot, with ``gif`` the animation, with ``strategy`` each
    robot's strategy as DOT and PNG.
    """
    result = SimulationResult(sim.world, sim.robots)
    started = time.perf_counter()
    result.simulated = asyncio.run(_run(sim, on_event, result.events, real_time))
    result.wall = time.perf_counter() - started
    out = sim.world.out_dir or sim.folder
    result.files["events"] = out / "events.jsonl"
    result.files["telemetry"] = out / "telemetry.jsonl"
    result.files["samples"] = write_samples(sim.world, out / "trajectories.json")
    if sim.environment is not None:
        played = sim.environment.scenario(sim.scenario)
        path = out / "generated-scenario.yaml"
        write_atomic(path, scenario_yaml(played, sim.environment.seed))
        result.files["scenario (generated)"] = path
    name = title or " + ".join(r.title for r in sim.robots)
    if trajectories:
        from fprimepy.sim.render import render_trajectories

        result.files["trajectories"] = render_trajectories(
            sim.world, out / "trajectories.png", title=name
        )
    if gif:
        from fprimepy.sim.render import render_animation

        result.files["animation"] = render_animation(
            sim.world, out / "run.gif", frame_step=frame_step, title=name
        )
    if strategy:
        from fprimepy.sim.strategy_picture import write_strategy_pictures

        for robot in sim.robots:
            if isinstance(robot.automaton, SymbolicAutomaton):
                continue  # not enumerated: no picture of its states
            points = {p.name: p.point for p in robot.decomposition.pieces}
            dot, png = write_strategy_pictures(
                robot.automaton,
                out,
                robot.title,
                points,
                places=robot.places.name,
                goals=robot.goals,
            )
            result.files[f"strategy {robot.title} (dot)"] = dot
            result.files[f"strategy {robot.title}"] = png
    return result


def write_samples(world: World, path: Path) -> Path:
    """Every vehicle's trajectory samples and the marks, as JSON (for other tools)."""
    data = {
        "vehicles": {
            name: {
                "kind": v.kind,
                "avoid": list(v.avoid),
                "samples": [
                    [
                        round(s.t, 3),
                        round(s.x, 2),
                        round(s.y, 2),
                        round(s.z, 2),
                        s.piece,
                        list(s.actions),
                    ]
                    for s in v.samples
                ],
            }
            for name, v in world.vehicles.items()
        },
        "marks": [vars(m) for m in world.marks],
        "photos": [{"t": p.t, "vehicle": p.vehicle, "path": str(p.path)} for p in world.photos],
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(data) + "\n", encoding="utf-8")
    tmp.replace(path)
    return path
