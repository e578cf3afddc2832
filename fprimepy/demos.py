"""The thesis's missions as ready-made demonstrations: specification -> strategy -> deployment -> run.

=================  ==================================================================
``rescap``         example 4-1, simulated as in §5.2: the drone patrols, attacks an
                   enemy, photographs a casualty (figure 5-9's log)
``rescap-rescar``  example 5-1 (§5.3): ResCap wakes the rescue car ResCar, which
                   drives to ResCap's region and back to ``left``
``alarm``          example 4-2: patrol drone A wakes alarm robot B at the post
``landmine``       example 4-3: drone R1 sends the clearer R2 to the mine's region
=================  ==================================================================
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from fprimepy.codegen import generate, generate_team, is_team_file
from fprimepy.core.fw import EventRecord
from fprimepy.errors import InputError, Location
from fprimepy.sim.runner import SimulationResult, generated_environment, prepare, simulate
from fprimepy.sim.scenario import load_scenario

__all__ = ("DEMOS", "SPECS", "Demo", "find_demo", "run_demo")

#: the repository's mission folder
SPECS = Path(__file__).resolve().parent.parent / "specs"


@dataclass(frozen=True)
class Demo:
    name: str
    spec: str  # a project file, or a team file of several robots (relative to specs/)
    #: the scenario file (relative to specs/); ``None``: an environment generated from the mission
    scenario: str | None
    title: str  # the robot's name in the log ("" for the project's)
    about: str

    @property
    def spec_path(self) -> Path:
        return SPECS / self.spec  # an absolute path stays as it is

    @property
    def scenario_path(self) -> Path | None:
        return SPECS / self.scenario if self.scenario is not None else None


DEMOS: dict[str, Demo] = {
    d.name: d
    for d in (
        Demo(
            "rescap",
            "rescap/rescap.yaml",
            "rescap/scenario.yaml",
            "ResCap",
            "thesis example 4-1 / §5.2: patrol, attack an enemy, photograph a casualty",
        ),
        Demo(
            "rescap-rescar",
            "rescap-rescar/team.yaml",
            "rescap-rescar/scenario.yaml",
            "ResCap + ResCar",
            "thesis example 5-1 / §5.3: ResCar fetches the casualty ResCap found",
        ),
        Demo(
            "alarm",
            "alarm/team.yaml",
            "alarm/scenario.yaml",
            "Patrol + Alarm",
            "thesis example 4-2: the patrol drone wakes the alarm robot",
        ),
        Demo(
            "landmine",
            "landmine/team.yaml",
            "landmine/scenario.yaml",
            "Landmine + Clearer",
            "thesis example 4-3: the mine detector sends the clearer to the mine",
        ),
    )
}


def find_demo(name: str, scenario: Path | None = None) -> Demo:
    """A demo by name, or one made of a mission (or team) file and its scenario.

    A path to a project or team file is a demo too; its scenario is ``scenario``, else the
    ``scenario.yaml`` beside it, else none (``Demo.scenario`` is ``None``: :func:`run_demo`
    generates an environment from the mission).

    Raises:
        InputError: an unknown name (with the closest one), or a scenario file that is not there.
    """
    if scenario is not None and not scenario.is_file():
        raise InputError("no such scenario file", Location(str(scenario)))
    demo = DEMOS.get(name)
    if demo is not None:
        if scenario is not None:
            demo = replace(demo, scenario=str(scenario.resolve()))
        return demo
    path = Path(name)
    if path.suffix in (".yaml", ".yml", ".spec") and path.is_file():
        chosen = scenario or path.parent / "scenario.yaml"
        found = str(chosen.resolve()) if chosen.is_file() else None
        return Demo(path.stem, str(path.resolve()), found, "", str(path))
    import difflib

    close = difflib.get_close_matches(name, list(DEMOS), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise InputError(
        f"unknown demo {name!r}{hint} (demos: {', '.join(DEMOS)}, or a mission or team file)"
    )


def run_demo(
    name: str,
    out: Path,
    *,
    scenario: Path | None = None,
    duration: float | None = None,
    on_event: Callable[[EventRecord], None] | None = None,
    log: Callable[[str], None] = lambda _: None,
    trajectories: bool = True,
    gif: bool = True,
    strategy: bool = True,
    frame_step: float = 1.0,
    real_time: bool = False,
    seed: int = 0,
) -> SimulationResult:
    """Synthesize, generate (into ``out/deployment``) and simulate demo ``name``; files go to ``out``.

    ``name`` is a demo of :data:`DEMOS` or a mission or team file (see :func:`find_demo`);
    ``scenario`` replaces the demo's scenario file and ``duration`` its length. A mission without
    a scenario runs in an environment generated from it (:mod:`fprimepy.sim.environment`: its
    sensors changed now and then from ``seed``, only as the strategy accepts), written to
    ``out/generated-scenario.yaml`` to replay.

    Raises:
        InputError: an unknown demo, or any error of the pipeline (nothing runs then).
    """
    demo = find_demo(name, scenario)
    if duration is not None and duration <= 0:
        raise InputError(f"--duration must be positive, not {duration}")
    plan = load_scenario(demo.scenario_path) if demo.scenario_path is not None else None
    if plan is not None and duration is not None:
        plan = replace(plan, duration=duration)
    log(f"{demo.name}: {demo.about}")
    folder = out / "deployment"
    if is_team_file(demo.spec_path):
        generate_team(demo.spec_path, folder, autostart=1.0, log=log)
    else:
        generate(demo.spec_path, folder, title=demo.title or None, autostart=1.0, log=log)
    log(f"deployment generated in {folder}")
    environment = None
    if plan is None:
        plan, environment = generated_environment(folder, seed=seed, duration=duration)
        log(
            f"no scenario: a generated environment is used (seed {seed}, {plan.duration:g} s; "
            "each sensor changed now and then, only as the strategy accepts)"
        )
    sim = prepare(folder, plan, out, environment=environment)
    return simulate(
        sim,
        on_event=on_event,
        trajectories=trajectories,
        gif=gif,
        strategy=strategy,
        frame_step=frame_step,
        title=demo.title,
        real_time=real_time,
    )
