"""``fprimepy generate SPEC --deployment DIR [--mode overwrite|append|clean]
[--strategy auto|explicit|symbolic] [--nodes [--real-world] [--scenario FILE]]``.

With ``--nodes`` the robots of ``DIR/distributed.yaml`` are the built-in simulator's, as in
``fprimepy demo``, and the scenario the nodes play is copied to ``DIR/scenario.yaml``; with
``--real-world`` they are the generated components (your code) and no scenario is played.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from fprimepy.formats.manifest import MissionEntry

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "generate",
        help="generate a runnable deployment from a mission specification",
        description="Synthesize the mission's strategy (or reuse one newer than the "
        "specification), verify it and write the deployment: topology.yaml, global_control.py, "
        "and per mission its module, configuration and one user module per action (written once, "
        "never overwritten). Several robots: a team file, or --mode append. Exit 3 with the "
        "diagnosis when the specification has no strategy.",
    )
    p.add_argument(
        "spec",
        nargs="?",
        help="mission project (.yaml), LTLMoP .spec, or a team file of several robots (not needed with --mode clean)",
    )
    p.add_argument("--deployment", "-d", required=True, metavar="DIR", help="the deployment folder")
    p.add_argument(
        "--mode",
        choices=("overwrite", "append", "clean"),
        default="overwrite",
        help="overwrite: the deployment holds this mission only (default); append: add one more "
        "robot; clean: remove what the generator wrote (user code stays)",
    )
    p.add_argument("--title", help="the mission's name in the log (default: from the project name)")
    p.add_argument(
        "--autostart",
        type=float,
        default=None,
        metavar="SECONDS",
        help="start the robots this long after the deployment starts",
    )
    p.add_argument(
        "--no-verify", action="store_true", help="do not verify the synthesized strategy"
    )
    p.add_argument(
        "--strategy",
        choices=("auto", "explicit", "symbolic"),
        default="auto",
        help="explicit: an automaton listing every state (what the C++ project compiles); "
        "symbolic: BDDs the executor steps without enumerating them, for strategies too large "
        "to list; auto (default): explicit unless it would pass 100,000 states or 500,000 "
        "transitions",
    )
    p.add_argument(
        "--nodes",
        action="store_true",
        help="also write distributed.yaml: each robot on its own node (process), services on "
        "'ground'; the robots are simulated (built-in simulator, as fprimepy demo) unless "
        "--real-world",
    )
    p.add_argument(
        "--real-world",
        action="store_true",
        help="with --nodes: the robots run the generated Start, Move and action components (your "
        "code, attached to real robots) instead of the built-in simulator's",
    )
    p.add_argument(
        "--scenario",
        default=None,
        metavar="FILE",
        help="with --nodes: the simulated world and environment timeline the nodes play, copied "
        "to DIR/scenario.yaml (default: scenario.yaml beside SPEC)",
    )
    p.set_defaults(func=_generate)


def _generate(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.cli import EXIT_UNREALIZABLE
    from fprimepy.codegen import UnrealizableSpec, clean, generate, generate_team, is_team_file
    from fprimepy.errors import InputError

    console = Console(highlight=False)
    folder = Path(args.deployment)
    if args.mode == "clean":
        result = clean(folder)
        console.print(
            f"removed {len(result.removed)} generated file(s); kept user code: {', '.join(result.kept) or 'none'}"
        )
        return 0
    if args.spec is None:
        raise InputError("generate: a specification is needed (except with --mode clean)")
    for given, option in ((args.real_world, "--real-world"), (args.scenario, "--scenario")):
        if given and not args.nodes:
            raise InputError(f"generate: {option} goes with --nodes")
    scenario = _scenario_source(args)
    if scenario is not None:
        from fprimepy.sim.scenario import load_scenario

        load_scenario(scenario)  # a bad file is refused before anything is written
    from fprimepy.formats.manifest import Manifest

    before = Manifest.read(folder) if folder.is_dir() else None
    copied_before = before is not None and "scenario.yaml" in before.shared
    try:
        if is_team_file(Path(args.spec)):
            results = generate_team(
                Path(args.spec),
                folder,
                autostart=args.autostart,
                verify=not args.no_verify,
                log=console.print,
                strategy=args.strategy,
            )
        else:
            results = [
                generate(
                    Path(args.spec),
                    folder,
                    mode=args.mode,
                    title=args.title,
                    autostart=args.autostart,
                    verify=not args.no_verify,
                    log=console.print,
                    before_write=_scenario_check(scenario, args.mode, folder),
                    strategy=args.strategy,
                )
            ]
    except UnrealizableSpec as exc:
        Console(stderr=True, highlight=False).print(f"error: {exc}")
        Console(stderr=True).print(exc.diagnosis)
        return EXIT_UNREALIZABLE
    for result in results:
        console.print(
            f"mission {result.mission}: wrote {len(result.written)} file(s) into {folder}"
        )
        if result.kept:
            console.print(f"kept user code: {', '.join(result.kept)}")
    console.print(f"run it: fprimepy run {folder / 'topology.yaml'}")
    if args.nodes:
        _write_nodes(
            folder,
            scenario,
            simulated=not args.real_world,
            stale=copied_before,
            log=console.print,
        )
    return 0


def _scenario_check(
    scenario: Path | None, mode: str, folder: Path
) -> Callable[[MissionEntry, tuple[tuple[str, str], ...]], None] | None:
    """Refuse, before anything is written, a scenario whose robots or sensors the deployment
    will not have (the robots of other missions in ``folder`` count in ``append`` mode)."""
    if scenario is None:
        return None

    def check(entry: MissionEntry, actions: tuple[tuple[str, str], ...]) -> None:
        from fprimepy.errors import InputError, Location
        from fprimepy.sim.runner import RobotInfo, check_scenario, mission_robots
        from fprimepy.sim.scenario import load_scenario

        loaded = load_scenario(scenario)
        for title, setup in loaded.robots.items():
            if title != entry.title and title.casefold() == entry.title.casefold():
                raise InputError(
                    f"the scenario's robot is {title!r}, the mission's title {entry.title!r}: "
                    f"generate with --title {title}",
                    Location(loaded.source, setup.line),
                )
        others = mission_robots(folder) if mode == "append" and folder.is_dir() else []
        robot = RobotInfo(entry.name, entry.title, tuple(entry.sensors), actions)
        check_scenario(loaded, [*others, robot])

    return check


def _scenario_source(args: argparse.Namespace) -> Path | None:
    """The scenario ``--nodes`` copies: ``--scenario``, else (simulated robots) the one beside
    the specification, if there is one.

    Raises:
        InputError: a ``--scenario`` that is not a file.
    """
    if args.scenario is not None:
        path = Path(args.scenario)
        if not path.is_file():
            from fprimepy.errors import InputError, Location

            raise InputError(f"--scenario: no scenario file {path}", Location(str(path)))
        return path
    if not args.nodes or args.real_world or args.spec is None:
        return None
    beside = Path(args.spec).parent / "scenario.yaml"
    return beside if beside.is_file() else None


def _write_nodes(
    folder: Path,
    scenario: Path | None,
    *,
    simulated: bool,
    stale: bool,
    log: Callable[[str], None],
) -> None:
    """``distributed.yaml`` (and its nodes file), with the simulator's robots unless not
    ``simulated``, and the scenario the nodes play as ``scenario.yaml`` (``stale``: the one there
    is an earlier copy, removed when there is none now)."""
    from fprimepy.codegen.generate import record_generated
    from fprimepy.files import write_atomic
    from fprimepy.sim.live import SCENARIO
    from fprimepy.sim.runner import check_scenario, mission_robots, use_simulator
    from fprimepy.sim.scenario import load_scenario
    from fprimepy.transport import assign_nodes

    robots = mission_robots(folder)
    copy = folder / SCENARIO
    if scenario is not None:
        check_scenario(load_scenario(scenario), robots)
    split = folder / "distributed.yaml"
    nodes = assign_nodes(
        folder / "topology.yaml",
        split,
        transform=(lambda instances: use_simulator(instances, robots)) if simulated else None,
    )
    files = [split.name, split.with_suffix(".nodes.yaml").name]
    if scenario is not None:
        if scenario.resolve() != copy.resolve():
            write_atomic(copy, scenario.read_text(encoding="utf-8"))
        files.append(copy.name)
    elif stale:
        copy.unlink(missing_ok=True)  # an earlier copy would play on this deployment
    record_generated(folder, files)
    names = sorted(set(nodes.values()))
    world = "the built-in simulator" if simulated else "your Start, Move and action components"
    log(
        f"nodes {', '.join(names)} (robots: {world}): fprimepy run {split} --node NAME (one process each)"
    )
    if scenario is not None:
        log(f"scenario {scenario} -> {copy}: the ground node plays it")
