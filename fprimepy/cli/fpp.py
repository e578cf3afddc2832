"""``fprimepy fpp export TOPOLOGY -o DIR``: the deployment as FPP files (and its JSON dictionary);
``fprimepy fpp project TOPOLOGY -o DIR --fprime-root PATH``: as an F Prime C++ project."""

from __future__ import annotations

import argparse

from fprimepy.cli._import_path import add_import_path_option

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "fpp",
        help="export a topology as F Prime FPP files",
        description="F Prime's modelling language: 'export' writes the topology as FPP checked by fpp-check; 'project' writes an F Prime C++ project that builds against the real framework.",
    )
    verbs = p.add_subparsers(dest="fpp_verb", required=True, metavar="VERB")
    e = verbs.add_parser(
        "export",
        help="write .fpp files for the types, ports, components, instances and topology",
        description="Write the topology as flat, classic FPP with explicit ids and opcodes.",
    )
    e.add_argument("topology", help="topology YAML file")
    add_import_path_option(e)
    e.add_argument("-o", "--output", required=True, metavar="DIR", help="folder to write")
    e.add_argument(
        "--dictionary",
        metavar="FILE",
        default=None,
        help="also write F Prime's JSON dictionary, made by fpp-to-dict from the export",
    )
    e.add_argument(
        "--check", action="store_true", help="run fpp-check on the export and report its errors"
    )
    e.add_argument(
        "--patterns",
        action="store_true",
        help="write FPP pattern specifiers (command connections instance ...) instead of the "
        "runtime's explicit pattern connections",
    )
    e.set_defaults(func=_export)
    pr = verbs.add_parser(
        "project",
        help="write an F Prime C++ project (FPP, C++, CMake) that builds against F Prime",
        description="Write the topology as an F Prime project: F Prime's own services, the "
        "mission components in C++, skeletons for the others; then `fprime-util generate && "
        "fprime-util build` in its deployment folder.",
    )
    pr.add_argument("topology", help="topology YAML file")
    add_import_path_option(pr)
    pr.add_argument("-o", "--output", required=True, metavar="DIR", help="project folder to write")
    pr.add_argument(
        "--fprime-root", required=True, metavar="PATH", help="the F Prime framework (v3.5) to use"
    )
    pr.set_defaults(func=_project)


def _project(args: argparse.Namespace) -> int:
    import time
    from pathlib import Path

    from rich.console import Console

    from fprimepy.fpp.project import fprime_project, write_project
    from fprimepy.topology import load_topology

    out = Console(highlight=False, soft_wrap=True)
    began = time.monotonic()
    folder = Path(args.output)
    project = fprime_project(load_topology(args.topology), Path(args.fprime_root), folder)
    written, kept = write_project(project, folder)
    out.print(
        f"wrote {folder}: {written} files ({kept} user files kept), "
        f"{len(project.generated)} generated components, {len(project.skeletons)} skeletons "
        f"in {time.monotonic() - began:.1f} s",
        markup=False,
    )
    out.print(
        f"build it: cd {folder / project.deployment} && fprime-util generate && fprime-util build",
        markup=False,
    )
    return 0


def _export(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.fpp import export_topology, fpp_check, fpp_dictionary, write_dictionary
    from fprimepy.topology import load_topology

    out = Console(highlight=False, soft_wrap=True)
    err = Console(stderr=True, highlight=False, soft_wrap=True)
    export = export_topology(load_topology(args.topology), patterns=args.patterns)
    dictionary = fpp_dictionary(export) if args.dictionary else None
    folder = export.write(args.output)
    out.print(f"wrote {folder}: {len(export.fpp_paths)} FPP files", markup=False)
    for note in export.serial_ports:
        out.print(f"note: exported as a serial port type: {note}", markup=False)
    if dictionary is not None:
        write_dictionary(dictionary, args.dictionary)
        out.print(
            f"wrote {args.dictionary}: {len(dictionary['commands'])} commands, "
            f"{len(dictionary['events'])} events, {len(dictionary['telemetryChannels'])} channels, "
            f"{len(dictionary['parameters'])} parameters",
            markup=False,
        )
    if args.check:
        result = fpp_check(folder, export.fpp_paths)
        for d in result.diagnostics:
            err.print(f"{d}", markup=False)
            if d.source_line:
                err.print(d.source_line, markup=False)
                err.print(" " * max(d.col - 1, 0) + "^", markup=False)
            for note in d.notes:
                err.print(f"  {note}", markup=False)
        if not result.ok:
            if not result.diagnostics:
                err.print(result.stderr.strip() or "fpp-check failed", markup=False)
            err.print(f"fpp-check: {len(result.diagnostics)} error(s)", markup=False)
            return 1
        out.print("fpp-check: ok", markup=False)
    return 0
