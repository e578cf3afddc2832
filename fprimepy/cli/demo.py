"""``fprimepy demo NAME [--out DIR]``: one of the thesis's missions end to end in the simulator."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ("register",)

_NAMES = ("rescap", "rescap-rescar", "alarm", "landmine")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "demo",
        help="run a thesis mission end to end: synthesis, generation, simulation, pictures",
        description="Demos: rescap (example 4-1, §5.2), rescap-rescar (example 5-1, §5.3), "
        "alarm (example 4-2), landmine (example 4-3). Any mission file runs too (a project "
        ".yaml, an LTLMoP .spec, a team file): with --scenario FILE, else the scenario.yaml "
        "beside it, else in an environment generated from the mission (each sensor changed now "
        "and then from --seed, only as the strategy accepts; written to "
        "OUT/generated-scenario.yaml to replay).",
    )
    p.add_argument(
        "name",
        metavar="NAME",
        help=f"one of: {', '.join(_NAMES)}; or a mission or team file (with its scenario.yaml; "
        "without one, an environment is generated from the mission)",
    )
    p.add_argument("--out", default=None, metavar="DIR", help="output folder (default: demo-NAME)")
    p.add_argument("--scenario", default=None, metavar="FILE", help="another scenario file")
    p.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="SECONDS",
        help="simulate this long (default: the scenario's; 60 for a generated environment)",
    )
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="N",
        help="the seed of a generated environment, for a mission without a scenario (default 0)",
    )
    p.add_argument("--no-gif", action="store_true", help="do not draw the animated GIF")
    p.add_argument(
        "--real-time", action="store_true", help="run at the speed of the wall clock (to watch it)"
    )
    p.add_argument("--all-events", action="store_true", help="also print diagnostic events")
    p.add_argument("--quiet", action="store_true", help="do not print the event log")
    p.set_defaults(func=_demo)


def _demo(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.core.fw import EventRecord, Severity
    from fprimepy.demos import run_demo
    from fprimepy.gds.records import event_text

    console = Console(highlight=False, soft_wrap=True)
    out = Path(args.out or f"demo-{Path(args.name).stem}")

    def show(record: EventRecord) -> None:
        if args.quiet:
            return
        if not args.all_events and (
            record.severity == Severity.DIAGNOSTIC or record.name == "OpCodeRegistered"
        ):
            return
        console.print(event_text(record))

    result = run_demo(
        args.name,
        out,
        scenario=Path(args.scenario) if args.scenario else None,
        duration=args.duration,
        on_event=show,
        log=lambda m: console.print(f"[dim]{m}[/dim]"),
        gif=not args.no_gif,
        real_time=args.real_time,
        seed=args.seed,
    )
    label = args.name if args.name in _NAMES else Path(args.name).stem
    speedup = result.simulated / result.wall if result.wall > 0 else float("inf")
    console.print(
        f"[bold]{label}[/bold]: {result.simulated:.1f} s simulated in {result.wall:.2f} s "
        f"({speedup:.0f}x real time), {len(result.events)} events"
    )
    for what, path in result.files.items():
        console.print(f"  {what:<28} {path}")
    if result.world.photos:
        console.print(f"  {'photos':<28} {len(result.world.photos)} in {out / 'photos'}")
    return 0
