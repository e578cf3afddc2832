"""``fprimepy spec``: check, compile and convert mission specifications.

::

    fprimepy spec check specs/rescap/rescap.yaml
    fprimepy spec compile firefighting.spec --format slugsin -o firefighting.slugsin
    fprimepy spec convert firefighting.spec -o firefighting.yaml
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "spec",
        help="check, compile and convert mission specifications",
        description="Mission specifications (structured English in an LTLMoP .spec or a project .yaml, or GR(1) LTL in YAML): check them, compile them to a GR(1) game, convert LTLMoP projects.",
    )
    verbs = p.add_subparsers(dest="spec_verb", required=True, metavar="SUBCOMMAND")

    check = verbs.add_parser(
        "check",
        help="parse and lower a specification; print a summary",
        description="Parse and lower a specification and print what it became: its propositions (sensors, actions, regions, pieces, encoding) and the conjuncts of each part of the game; with --ltl every sentence with its LTL.",
    )
    check.add_argument("file", help="an LTLMoP .spec, a project .yaml or a GR(1) .yaml")
    check.add_argument(
        "--ltl", action="store_true", help="also print every sentence with the LTL it became"
    )
    check.set_defaults(func=_check)

    comp = verbs.add_parser(
        "compile",
        help="write the GR(1) game as JSON, .slugsin or JTLV",
        description="Compile a specification into its GR(1) game and write it for other solvers: fprimepy's JSON, slugs' .slugsin, or JTLV's .smv/.ltl pair.",
    )
    comp.add_argument("file", help="an LTLMoP .spec, a project .yaml or a GR(1) .yaml")
    comp.add_argument(
        "--format",
        choices=("json", "slugsin", "jtlv"),
        default="json",
        help="json (fprimepy's, default), slugsin (slugs) or jtlv (.smv and .ltl)",
    )
    comp.add_argument(
        "-o",
        "--output",
        required=True,
        help="the output file (jtlv: OUT.smv and OUT.ltl are written)",
    )
    comp.set_defaults(func=_compile)

    conv = verbs.add_parser(
        "convert",
        help="convert an LTLMoP .spec into a native project",
        description="Convert an LTLMoP .spec (with its .regions) into a native project .yaml that compiles to the same game.",
    )
    conv.add_argument("file", help="the LTLMoP .spec file")
    conv.add_argument("-o", "--output", required=True, help="the project .yaml to write")
    conv.add_argument(
        "--inline",
        action="store_true",
        help="put the sentences in the project file instead of a sibling .txt",
    )
    conv.set_defaults(func=_convert)


def _check(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.spec import compile_path

    compiled = compile_path(args.file)
    console = Console(highlight=False)
    console.print(compiled)
    if args.ltl:
        console.print(compiled.ltl_table())
    return 0


def _compile(args: argparse.Namespace) -> int:
    from fprimepy.spec import compile_path, game_to_json, write_jtlv, write_slugsin

    compiled = compile_path(args.file)
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    if args.format == "json":
        data = game_to_json(compiled.game, compiled.project.options.semantics)
        out.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
        written = [out]
    elif args.format == "slugsin":
        write_slugsin(compiled.game, out)
        written = [out]
    else:
        stem = out.with_suffix("") if out.suffix in (".smv", ".ltl") else out
        smv, ltl = stem.with_name(stem.name + ".smv"), stem.with_name(stem.name + ".ltl")
        write_jtlv(compiled.game, smv, ltl)
        written = [smv, ltl]
    print("wrote " + ", ".join(str(w) for w in written))
    return 0


def _convert(args: argparse.Namespace) -> int:
    from fprimepy.errors import InputError, Location
    from fprimepy.spec import load_project, parse_sentence, project_to_yaml
    from fprimepy.spec.parser import sentence_lines

    source = Path(args.file)
    if source.suffix.lower() != ".spec":
        raise InputError("'spec convert' reads an LTLMoP .spec file", Location(str(source)))
    project = load_project(source)
    if project.options.parser == "structured":
        for sl in sentence_lines(project.source.lines):
            parse_sentence(sl.text, sl.line, project.source.file)
    out = Path(args.output)
    map_file = None
    if project.map_path is not None:
        map_file = os.path.relpath(project.map_path.resolve(), out.parent.resolve())
        map_file = Path(map_file).as_posix()
    spec_file = None if args.inline else out.with_suffix(".txt")
    text = project_to_yaml(project, spec_file.name if spec_file else None, map_file)
    out.parent.mkdir(parents=True, exist_ok=True)
    if spec_file is not None:
        spec_file.write_text(project.source.text.rstrip("\n") + "\n", encoding="utf-8")
    out.write_text(text, encoding="utf-8")
    print(f"wrote {out}" + (f" and {spec_file}" if spec_file else ""))
    return 0
