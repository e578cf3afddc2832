"""Starting points, as ``fprime-util new`` makes them for F Prime users: a component and its unit
test, a deployment, a mission project.

Each function checks its input, refuses to overwrite any file (nothing is written then), writes
every file atomically and returns a :class:`Scaffold`: what was written and what to run next.
"""

from __future__ import annotations

import keyword
import re
import shlex
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, get_args

from fprimepy.errors import InputError
from fprimepy.files import write_atomic
from fprimepy.scaffold import templates

__all__ = (
    "KINDS",
    "Kind",
    "Scaffold",
    "component_files",
    "deployment_files",
    "mission_files",
    "new_component",
    "new_deployment",
    "new_mission",
    "snake_case",
    "write_new",
)

Kind = Literal["active", "queued", "passive"]
KINDS: tuple[Kind, ...] = get_args(Kind)

_CAMEL = re.compile(r"[A-Z][A-Za-z0-9]*")
_MISSION = re.compile(r"[a-z][a-z0-9_]*")

#: the module-level names of the templates, which a component's class must not shadow
_TAKEN = frozenset(
    {
        "Any",
        "Amount",
        "ActiveComponent",
        "CmdResponse",
        "ComponentHarness",
        "PassiveComponent",
        "Port",
        "QueuedComponent",
        "Sched",
        "Severity",
        "U32",
    }
)

#: module names that would hide a package the component, its test or the tools need
_MODULES_TAKEN = frozenset(sys.stdlib_module_names) | {
    "conftest",
    "fprimepy",
    "mypy",
    "pytest",
    "ruff",
    "yaml",
}


@dataclass(frozen=True)
class Scaffold:
    """What ``fprimepy new`` wrote and the commands to try next."""

    written: tuple[Path, ...]
    next: tuple[str, ...]


def snake_case(name: str) -> str:
    """``SignalGen`` -> ``signal_gen``, ``HTTPServer`` -> ``http_server``, ``Blinker2`` -> ``blinker2``."""
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name).lower()


def _check_component_name(name: str) -> str:
    """The module name of component ``name``, once ``name`` is known to be usable."""
    if not _CAMEL.fullmatch(name) or keyword.iskeyword(name):
        raise InputError(
            f"component name {name!r} is not a CamelCase Python identifier "
            "(a capital letter, then letters and digits, as in Blinker or SignalGen)"
        )
    if name in _TAKEN:
        raise InputError(
            f"component name {name!r} is a name the component's module already uses; choose another"
        )
    if name.startswith("Test"):
        raise InputError(
            f"component name {name!r} starts with Test: pytest would collect the class as a test"
        )
    module = snake_case(name)
    if module in _MODULES_TAKEN:
        raise InputError(
            f"component name {name!r} makes the module {module}.py, which would hide the "
            f"package {module!r}; choose another"
        )
    return module


def _check_kind(kind: str) -> Kind:
    for known in KINDS:
        if kind == known:
            return known
    raise InputError(f"component kind {kind!r} is not one of {', '.join(KINDS)}")


def _package_of(folder: Path) -> str:
    """The dotted package of ``folder`` ("" if it is no package): its ``__init__.py`` parents."""
    parts: list[str] = []
    here = folder.resolve()
    while (here / "__init__.py").is_file() and here.name.isidentifier():
        parts.insert(0, here.name)
        here = here.parent
    return ".".join(parts)


def _python_tuple(names: list[str]) -> str:
    return "(" + ", ".join(f'"{n}"' for n in names) + ("," if len(names) == 1 else "") + ")"


def component_files(
    name: str, kind: str, folder: Path, *, package: str | None = None
) -> dict[Path, str]:
    """The component module ``folder/<snake name>.py`` and its test ``folder/test_<snake name>.py``.

    ``package`` is the dotted package of ``folder`` that the test imports the module from
    (default: found from the ``__init__.py`` files of ``folder`` and its parents).

    Raises:
        InputError: ``name`` is not a CamelCase identifier the module can use, or ``kind`` is
            not one of :data:`KINDS`.
    """
    module = _check_component_name(name)
    chosen = _check_kind(kind)
    package = _package_of(folder) if package is None else package
    dotted = f"{package}.{module}" if package else module
    exported = sorted([name, "Amount"] if chosen == "queued" else [name])
    values = {"Name": name, "module": dotted, "all": _python_tuple(exported)}
    return {
        folder / f"{module}.py": templates.COMPONENTS[chosen].substitute(values),
        folder / f"test_{module}.py": templates.TESTS[chosen].substitute(values),
    }


def _topology_name(folder: Path) -> str:
    """``my-robot`` -> ``MyRobot``; ``Deployment`` when the folder's name has no letters."""
    words = re.findall(r"[A-Za-z0-9]+", folder.resolve().name)
    name = "".join(w[0].upper() + w[1:] for w in words)
    return name if name[:1].isalpha() else "Deployment"


def deployment_files(folder: Path) -> dict[Path, str]:
    """``folder/topology.yaml`` (the standard services and a component ``Blinker``) and the
    package ``folder/app/`` with the component and its test."""
    package, name, instance = "app", "Blinker", "blinker"
    topology = _topology_name(folder)
    files = {
        folder / "topology.yaml": templates.DEPLOYMENT_TOPOLOGY.substitute(
            topology=topology,
            package=package,
            module=f"{package}.{snake_case(name)}",
            Name=name,
            instance=instance,
            instance_key=f"{instance}:".ljust(13),
        ),
        folder / package / "__init__.py": templates.DEPLOYMENT_PACKAGE.substitute(
            topology=topology
        ),
    }
    files.update(component_files(name, "active", folder / package, package=package))
    return files


def _check_mission_name(name: str) -> str:
    if not _MISSION.fullmatch(name) or keyword.iskeyword(name):
        raise InputError(
            f"mission name {name!r} is not a lower-case Python identifier "
            "(a letter a-z, then letters a-z, digits and underscores, as in patrol)"
        )
    if name in _MODULES_TAKEN:
        raise InputError(
            f"mission name {name!r} would make a package {name!r} that hides another; choose another"
        )
    return name


def _title(name: str) -> str:
    """The robot's name in the log and the scenario, as ``fprimepy generate`` makes it."""
    return "".join(part.capitalize() for part in name.split("_"))


def mission_files(folder: Path, name: str = "patrol") -> dict[Path, str]:
    """The project ``folder/<name>.yaml``, its map ``map.yaml`` and ``scenario.yaml``.

    Raises:
        InputError: ``name`` is not a lower-case identifier.
    """
    values = {"name": _check_mission_name(name), "Title": _title(name)}
    return {
        folder / f"{name}.yaml": templates.MISSION_PROJECT.substitute(values),
        folder / "map.yaml": templates.MISSION_MAP.substitute(values),
        folder / "scenario.yaml": templates.MISSION_SCENARIO.substitute(values),
    }


def write_new(files: Mapping[Path, str]) -> tuple[Path, ...]:
    """Write ``files``, each atomically, when none of them exists yet.

    Raises:
        InputError: one of them (named) exists, or a folder on its way is a file; nothing is
            written then.
    """
    for path in files:
        if path.exists() or path.is_symlink():
            raise InputError(f"{path} exists already; not overwriting it (nothing written)")
        for parent in path.parents:
            if parent.exists() and not parent.is_dir():
                raise InputError(f"{parent} is not a folder (nothing written)")
    return tuple(write_atomic(path, text) for path, text in files.items())


def _sh(*words: str | Path) -> str:
    return shlex.join(str(w) for w in words)


def new_component(name: str, kind: str, folder: Path | str) -> Scaffold:
    """Write component ``name`` of ``kind`` and its pytest test into ``folder``.

    Raises:
        InputError: a bad name or kind, or a file that exists already (nothing is written).
    """
    folder = Path(folder)
    written = write_new(component_files(name, kind, folder))
    return Scaffold(written, (_sh("pytest", written[1]),))


def new_deployment(folder: Path | str) -> Scaffold:
    """Write a deployment into ``folder``: ``topology.yaml`` and the package ``app/``.

    Raises:
        InputError: a file that exists already (nothing is written).
    """
    folder = Path(folder)
    written = write_new(deployment_files(folder))
    topology = written[0]
    return Scaffold(
        written,
        (
            _sh("fprimepy", "check", topology),
            _sh("fprimepy", "run", topology, "--duration", "3"),
            _sh("pytest", folder / "app"),
        ),
    )


def new_mission(folder: Path | str, name: str = "patrol") -> Scaffold:
    """Write the mission project ``name`` into ``folder``: the project, its map, a scenario.

    Raises:
        InputError: a bad name, or a file that exists already (nothing is written).
    """
    folder = Path(folder)
    written = write_new(mission_files(folder, name))
    project = written[0]
    return Scaffold(
        written,
        (
            _sh("fprimepy", "spec", "check", project),
            _sh("fprimepy", "synth", project),
            _sh("fprimepy", "demo", project, "--out", f"demo-{name}", "--no-gif"),
        ),
    )
