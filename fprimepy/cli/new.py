"""``fprimepy new``: start a component, a deployment or a mission from a template.

::

    fprimepy new component Blinker --kind active -o mypkg
    fprimepy new deployment mydeployment
    fprimepy new mission mymission
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from fprimepy.scaffold import Scaffold

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "new",
        help="start a component, a deployment or a mission from a template",
        description="Write a starting point, as fprime-util new does for F Prime: a component and "
        "its pytest unit test, a deployment (topology and a component package) or a mission "
        "project (specification, map, scenario). Existing files are never overwritten: one that "
        "exists is named and nothing is written (exit 2).",
    )
    verbs = p.add_subparsers(dest="new_verb", required=True, metavar="WHAT")

    component = verbs.add_parser(
        "component",
        help="a component module and its unit test",
        description="Write NAME's module, DIR/<name>.py (one command, one event, one telemetry "
        "channel, one parameter, and an input port a rate group drives), and its pytest test "
        "DIR/test_<name>.py, which uses fprimepy.testing.ComponentHarness.",
    )
    component.add_argument(
        "name", metavar="NAME", help="the component's class, in CamelCase (e.g. Blinker)"
    )
    component.add_argument(
        "--kind",
        choices=("active", "queued", "passive"),
        default="active",
        help="active (its own task; default), queued (a rate group handles its queue) or passive",
    )
    component.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        default=".",
        help="the folder to write into (default: the current folder; made if missing)",
    )
    component.set_defaults(func=_component)

    deployment = verbs.add_parser(
        "deployment",
        help="a topology with the standard services and a component package",
        description="Write DIR/topology.yaml (command dispatcher, event logger, telemetry store, "
        "parameter database, time source, a rate group at 2 Hz, and the component blinker) and "
        "the package DIR/app/ with the component Blinker and its test.",
    )
    deployment.add_argument(
        "folder", metavar="DIR", help="the deployment's folder (made if missing)"
    )
    deployment.set_defaults(func=_deployment)

    mission = verbs.add_parser(
        "mission",
        help="a mission project: specification, map and scenario",
        description="Write a mission project in structured English, DIR/<name>.yaml (one sensor "
        "with a reaction, one action, a patrol), its map of four rooms, DIR/map.yaml, and a "
        "scenario for the simulator, DIR/scenario.yaml.",
    )
    mission.add_argument("folder", metavar="DIR", help="the project's folder (made if missing)")
    mission.add_argument(
        "--name",
        default="patrol",
        help="the mission's name, a lower-case identifier (default: patrol)",
    )
    mission.set_defaults(func=_mission)


def _component(args: argparse.Namespace) -> int:
    from fprimepy.scaffold import new_component

    return _report(new_component(args.name, args.kind, args.output))


def _deployment(args: argparse.Namespace) -> int:
    from fprimepy.scaffold import new_deployment

    return _report(new_deployment(args.folder))


def _mission(args: argparse.Namespace) -> int:
    from fprimepy.scaffold import new_mission

    return _report(new_mission(args.folder, args.name))


def _report(done: Scaffold) -> int:
    from rich.console import Console

    console = Console(highlight=False, soft_wrap=True)
    for path in done.written:
        console.print(f"wrote {path}", markup=False, soft_wrap=True)
    console.print("next:", markup=False)
    for command in done.next:
        console.print(f"  {command}", markup=False)
    return 0
