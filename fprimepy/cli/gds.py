"""``fprimepy gds``: the interactive ground console.

``fprimepy gds TOPOLOGY`` runs the deployment in this process; ``fprimepy gds --connect HOST:PORT``
attaches to a deployment started with ``fprimepy run TOPOLOGY --serve HOST:PORT`` (F Prime framing
over TCP), with the dictionary the server sends (``--dictionary FILE`` overrides it). Every run
logs its events, telemetry and commands to ``--log-dir`` (default ``gds-logs/<date-time>``), for
``fprimepy log show``.
"""

from __future__ import annotations

import argparse

from fprimepy.cli._ground_options import add_token_option
from fprimepy.cli._import_path import add_import_path_option

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "gds",
        help="interactive ground console",
        description="The interactive ground console: run TOPOLOGY here, or --connect to a "
        "'fprimepy run --serve'. The dictionary comes from the server; --dictionary FILE "
        "overrides it.",
    )
    p.add_argument("topology", nargs="?", default=None, help="run this topology here")
    add_import_path_option(p)
    p.add_argument("--connect", default=None, metavar="HOST:PORT", help="attach to 'run --serve'")
    p.add_argument(
        "--dictionary",
        default=None,
        metavar="FILE",
        help="with --connect: JSON dictionary or topology YAML (default: the server's)",
    )
    add_token_option(p)
    p.add_argument("--log-dir", default=None, metavar="DIR", help="run log folder")
    p.add_argument("--virtual-time", action="store_true", help="in-process: virtual clock")
    p.set_defaults(func=_gds)


def _gds(args: argparse.Namespace) -> int:
    import asyncio
    from pathlib import Path

    from fprimepy.gds.console import ConsoleApp
    from fprimepy.gds.runlog import RunLog
    from fprimepy.gds.session import default_log_dir, open_ground

    folder = Path(args.log_dir) if args.log_dir else default_log_dir()

    async def main() -> bool:
        apps: list[ConsoleApp] = []
        logs: list[RunLog] = []

        def prepare(ground: object) -> None:
            # the options are valid and the ground is ready: only now is anything written
            logs.append(RunLog(folder))
            title = f"fprimepy gds {args.topology or args.connect}"
            apps.append(ConsoleApp(ground, title=title, log=logs[0]))

        try:
            async with open_ground(
                topology=args.topology,
                connect=args.connect,
                dictionary=args.dictionary,
                virtual_time=args.virtual_time,
                prepare=prepare,
                token_file=args.token_file,
            ):
                await apps[0].run()
        finally:
            for log in logs:
                log.close()
        return bool(logs)

    if asyncio.run(main()):
        print(f"run log: {folder}")
    return 0
