"""A topology as a set of FPP files (:class:`FppExport`), and writing them without half-writes.

Layout of an export folder::

    framework.fpp                       F Prime stubs (drop in a real F Prime build)
    types.fpp                           the enums commands, events, channels and params use
    ports.fpp                           the port types (F Prime's own are referenced, not defined)
    <module path>/<C>.fpp               one per component class, in its Python package's module
    instances.fpp                       every instance: base id, queue size, priority
    topology.fpp                        the topology and its connection graphs
    files.txt                           the .fpp files, one a line: fpp-check $(cat files.txt)
"""

from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.fpp.components import component_definition
from fprimepy.fpp.framework import FRAMEWORK_FPP
from fprimepy.fpp.layout import HEADER, in_modules
from fprimepy.fpp.ports import PortCatalog
from fprimepy.fpp.symbols import FRAMEWORK_ENUMS, FRAMEWORK_PORTS, Symbols
from fprimepy.fpp.topology import instances_fpp, topology_fpp
from fprimepy.fpp.types import enum_definition
from fprimepy.topology import Topology

__all__ = (
    "FILE_LIST",
    "FRAMEWORK_FILE",
    "TOPOLOGY_FILE",
    "FppExport",
    "FppFile",
    "export_topology",
)

FRAMEWORK_FILE = "framework.fpp"
TOPOLOGY_FILE = "topology.fpp"
FILE_LIST = "files.txt"


@dataclass(frozen=True)
class FppFile:
    """One exported file: its path relative to the export folder and its text."""

    path: str
    text: str


@dataclass(frozen=True)
class FppExport:
    """The FPP text of one topology: files in dependency order (framework first, topology last)."""

    topology: str
    files: tuple[FppFile, ...]
    deployment_topology: str  # topology.fpp as a `deployment topology` (what fpp-to-dict needs)
    serial_ports: tuple[str, ...] = ()  # port types exported as `serial`, with the reason

    @property
    def fpp_paths(self) -> list[str]:
        return [f.path for f in self.files if f.path.endswith(".fpp")]

    def text(self, path: str) -> str:
        """The text of the file at ``path`` (``"topology.fpp"``, ``"components/demo/Counter.fpp"``)."""
        for f in self.files:
            if f.path == path:
                return f.text
        raise KeyError(path)

    def __rich_console__(self, console: Any, options: Any) -> Any:
        from rich.table import Table

        table = Table(title=f"FPP export of {self.topology}", title_justify="left")
        table.add_column("file")
        table.add_column("lines", justify="right")
        for f in self.files:
            table.add_row(f.path, str(f.text.count("\n")))
        yield table
        for note in self.serial_ports:
            yield f"serial port type: {note}"

    def write_into(self, folder: Path, *, deployment: bool = False) -> None:
        """Write every file under ``folder`` (which must exist); ``deployment`` for fpp-to-dict."""
        for f in self.files:
            target = folder / f.path
            target.parent.mkdir(parents=True, exist_ok=True)
            text = self.deployment_topology if deployment and f.path == TOPOLOGY_FILE else f.text
            target.write_text(text, encoding="utf-8")

    def write(self, folder: Path | str) -> Path:
        """Write the export as ``folder``, atomically: into a temporary sibling, then renamed.

        A folder already there is replaced only if it holds an earlier export (its ``files.txt``).

        Raises:
            InputError: if ``folder`` exists and is not an earlier export.
        """
        target = Path(folder)
        if target.exists() and (
            not target.is_dir() or (any(target.iterdir()) and not (target / FILE_LIST).is_file())
        ):
            raise InputError(
                f"the folder exists and is not an fprimepy FPP export (no {FILE_LIST}); "
                "choose another folder or remove it",
                Location(str(target)),
            )
        target.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
        try:
            self.write_into(staging)
            if target.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
                os.replace(target, old / target.name)
                os.replace(staging, target)
                shutil.rmtree(old)
            else:
                os.replace(staging, target)
        finally:
            if staging.exists():
                shutil.rmtree(staging)
        return target


def _component_file(name: tuple[str, ...]) -> str:
    return "/".join((*name[:-1], f"{name[-1]}.fpp"))


def _check_top_level(topology: Topology, symbols: Symbols) -> None:
    """FPP puts modules, instances and the topology in one top-level scope: names must differ."""
    modules = {name[0] for name in symbols.owners} | {
        name[0] for name in (*FRAMEWORK_ENUMS.values(), *FRAMEWORK_PORTS.values())
    }
    for instance in topology.spec.instances:
        if instance in modules:
            raise InputError(
                f"instance {instance!r} has the name of the FPP module {instance!r} (a Python "
                "package of the deployment); FPP needs them distinct: rename the instance",
                Location(topology.source),
            )
    if topology.name in modules or topology.name in topology.spec.instances:
        other = "FPP module" if topology.name in modules else "instance"
        raise InputError(
            f"topology {topology.name!r} has the name of the {other} {topology.name!r}; "
            "FPP needs them distinct: rename the topology",
            Location(topology.source),
        )


def export_topology(topology: Topology, *, patterns: bool = False) -> FppExport:
    """The FPP export of a checked topology (see the module docstring for the files).

    ``patterns`` writes FPP pattern specifiers instead of the runtime's explicit pattern
    connections (FPP then numbers the dispatcher's and PrmDb's ports itself).

    Raises:
        InputError: for a name FPP cannot write, a type with no FPP equivalent, or clashing names.
    """
    symbols = Symbols()
    catalog = PortCatalog(symbols)
    component_names: dict[type, tuple[str, ...]] = {}
    component_files: list[FppFile] = []
    for instance in topology.spec.instances:
        cls = topology.classes[instance]
        if cls in component_names:
            continue
        name = symbols.name(cls, "component")
        component_names[cls] = name
        lines = component_definition(cls, topology.model(instance), catalog, name[-1])
        text = "\n".join([HEADER, "", *in_modules([(name[:-1], lines)])])
        component_files.append(FppFile(_component_file(name), text.rstrip("\n") + "\n"))
    _check_top_level(topology, symbols)

    files = [FppFile(FRAMEWORK_FILE, FRAMEWORK_FPP)]
    if symbols.enums:
        enums = [
            (name[:-1], enum_definition(cls, name[-1], "")) for cls, name in symbols.enums.items()
        ]
        files.append(FppFile("types.fpp", "\n".join([HEADER, "", *in_modules(enums)])))
    if catalog.definitions:
        ports = [(name[:-1], lines) for name, lines in catalog.definitions.items()]
        files.append(FppFile("ports.fpp", "\n".join([HEADER, "", *in_modules(ports)])))
    files += component_files
    files.append(FppFile("instances.fpp", instances_fpp(topology, component_names)))
    files.append(FppFile(TOPOLOGY_FILE, topology_fpp(topology, patterns=patterns)))
    listing = "".join(f"{f.path}\n" for f in files)
    files.append(FppFile(FILE_LIST, listing))
    serial = tuple(f"{p.__module__}.{p.__qualname__}: {why}" for p, why in catalog.serial.items())
    return FppExport(
        topology.name,
        tuple(files),
        topology_fpp(topology, patterns=patterns, deployment=True),
        serial,
    )
