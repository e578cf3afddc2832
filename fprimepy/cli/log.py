"""``fprimepy log show DIR``: review a run's events (and commands, telemetry) with console filters;
``fprimepy log plot DIR CHANNEL... -o FILE.png``: channels over time, as a picture."""

from __future__ import annotations

import argparse

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "log",
        help="review run logs",
        description="Review the logs that 'fprimepy run --log-dir DIR' writes (events.jsonl, "
        "telemetry.jsonl): print their events (show), or draw channels over time (plot).",
    )
    verbs = p.add_subparsers(dest="log_verb", required=True, metavar="VERB")
    show = verbs.add_parser(
        "show",
        help="print a run log's events, filtered",
        description="Print the events of a run log in time order, filtered by component, severity, name or time.",
    )
    show.add_argument("folder", metavar="DIR", help="a log folder (events.jsonl ...)")
    show.add_argument(
        "-c", "--component", action="append", default=[], metavar="NAME", help="only this instance"
    )
    show.add_argument(
        "-s", "--severity", default=None, metavar="LEVEL", help="this severity and more severe"
    )
    show.add_argument("--search", default="", metavar="TEXT", help="only events containing TEXT")
    show.add_argument("--commands", action="store_true", help="also list the commands sent")
    show.add_argument(
        "--telemetry", action="store_true", help="also list the last value of each channel"
    )
    show.set_defaults(func=_show)
    plot = verbs.add_parser(
        "plot",
        help="draw channels over time into a picture",
        description="Draw telemetry channels of a run log over time (seconds since the log's "
        "first sample), one subplot a channel, into a PNG (or SVG, PDF ... by the suffix of -o).",
    )
    plot.add_argument("folder", metavar="DIR", help="a log folder (telemetry.jsonl ...)")
    plot.add_argument(
        "channels", nargs="+", metavar="CHANNEL", help="a channel, instance.NAME (one or more)"
    )
    plot.add_argument(
        "-o", "--output", required=True, metavar="FILE", help="the picture to write (FILE.png)"
    )
    plot.add_argument("--title", default=None, help="the picture's title (default: DIR: CHANNELS)")
    plot.set_defaults(func=_plot)


def _when(value: object) -> str:
    """A logged time (the time tag's seconds) as the console shows it; a bad one as it is."""
    from fprimepy.gds.records import time_text
    from fprimepy.gds.runlog import log_time

    t = log_time(value)
    return time_text(t) if t is not None else str(value)[:40]


def _show(args: argparse.Namespace) -> int:
    import difflib
    from pathlib import Path

    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    from fprimepy.core.fw import Severity
    from fprimepy.errors import InputError, Location
    from fprimepy.gds.records import event_text
    from fprimepy.gds.runlog import Damage, EventFilter, log_time, read_events, read_jsonl

    folder = Path(args.folder)
    if not folder.is_dir():
        raise InputError("not a log folder", Location(str(folder)))
    if not any((folder / f"{n}.jsonl").exists() for n in ("events", "telemetry", "commands")):
        raise InputError(
            "no events.jsonl, telemetry.jsonl or commands.jsonl here", Location(str(folder))
        )
    severity = None
    if args.severity is not None:
        severity = Severity.__members__.get(args.severity.upper())
        if severity is None:
            close = difflib.get_close_matches(
                args.severity.upper(), list(Severity.__members__), n=1
            )
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"--severity: unknown severity {args.severity!r}{hint}")
    keep = EventFilter(set(args.component), severity, args.search)
    console = Console(highlight=False, soft_wrap=True)
    damage = Damage()
    events = [e for e in read_events(folder, damage) if keep.accepts(e)]
    for record in events:
        console.print(event_text(record))
    if args.commands:
        path = folder / "commands.jsonl"
        for number, c in read_jsonl(path, damage):
            given = c.get("args", [])
            if not isinstance(given, list):
                damage.add(path, number, "bad command entry: 'args' is not a list")
                continue
            shown = " ".join(str(a) for a in given)
            console.print(
                Text(
                    f"{_when(c.get('time', 0))} command {c.get('command')} {shown} "
                    f"-> {c.get('response')}"
                )
            )
    if args.telemetry:
        path = folder / "telemetry.jsonl"
        latest: dict[str, dict[str, object]] = {}
        for number, t in read_jsonl(path, damage):
            if not isinstance(t.get("channel"), str) or log_time(t.get("time")) is None:
                damage.add(path, number, "bad telemetry entry: needs a channel and a time")
                continue
            latest[t["channel"]] = t
        table = Table("channel", "value", "time")
        for name in sorted(latest):
            table.add_row(
                Text(name), Text(str(latest[name].get("value"))), _when(latest[name].get("time", 0))
            )
        console.print(table)
    console.print(f"[dim]{len(events)} event(s) shown (filter: {keep.describe()})[/dim]")
    summary = damage.summary()
    if summary is not None:
        console.print(Text(summary, style="yellow"))
    return 0


def _plot(args: argparse.Namespace) -> int:
    from pathlib import Path

    from fprimepy.errors import InputError, Location
    from fprimepy.gds.logplot import plot_channels
    from fprimepy.gds.runlog import Damage

    folder = Path(args.folder)
    if not folder.is_dir():
        raise InputError("not a log folder", Location(str(folder)))
    damage = Damage()
    written = plot_channels(
        folder, list(args.channels), args.output, title=args.title, damage=damage
    )
    print(f"wrote {written}")
    summary = damage.summary()
    if summary is not None:
        print(summary)
    return 0
