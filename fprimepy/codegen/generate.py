"""The mission generator (the thesis's FPBuilder): a specification becomes a runnable deployment.

``generate(spec, folder, mode)`` compiles the specification, synthesizes its strategy (or reuses one
newer than the specification), verifies it, and writes the deployment:

* ``topology.yaml`` and ``global_control.py`` (shared; regenerated every time);
* ``<mission>/mission.py``, ``<mission>/config/`` (the specification, the strategy, the map, the
  mission's configuration) and ``<mission>/actions/__init__.py`` (regenerated);
* ``<mission>/actions/<action>.py``: user code, written once, never overwritten or removed.

Modes: ``overwrite`` replaces the deployment's missions with this one, ``append`` adds one more
robot, ``clean`` removes what the generator made (user code stays). Everything is computed before
anything is written, so bad input leaves the folder as it was.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from fprimepy.codegen.manifest import MANIFEST, Manifest, MissionEntry
from fprimepy.codegen.templates import (
    MissionModel,
    action_module,
    global_control_module,
    mission_module,
    topology_yaml,
)
from fprimepy.errors import InputError, Location
from fprimepy.files import write_atomic
from fprimepy.logic import Automaton
from fprimepy.logic.serial import formula_to_data
from fprimepy.logic.types import Semantics

__all__ = (
    "GenerationResult",
    "Mode",
    "UnrealizableSpec",
    "clean",
    "generate",
    "record_generated",
    "write_shared",
)

Mode = Literal["overwrite", "append", "clean"]


class UnrealizableSpec(InputError):
    """The specification has no strategy; ``diagnosis`` says why (rich renderable)."""

    def __init__(self, message: str, diagnosis: Any) -> None:
        super().__init__(message)
        self.diagnosis = diagnosis


@dataclass
class GenerationResult:
    folder: Path
    mission: str
    written: list[str] = field(default_factory=list)
    kept: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    reused_strategy: bool = False
    states: int = 0


def _identifier(name: str, where: str) -> str:
    ident = name.strip().replace("-", "_").replace(" ", "_").lower()
    if not ident.isidentifier():
        raise InputError(
            f"mission name {name!r} is not usable as a Python package name", Location(where)
        )
    return ident


def _title(name: str) -> str:
    if any(c.isupper() for c in name):
        return name[0].upper() + name[1:]
    return "".join(p.capitalize() for p in name.replace("-", "_").split("_"))


def check_folder(folder: Path) -> Manifest | None:
    """The folder's manifest; a missing or empty folder is a new deployment.

    Raises:
        InputError: if the folder holds files but is not a fprimepy deployment.
    """
    if folder.exists() and not folder.is_dir():
        raise InputError(f"{folder} is not a folder", Location(str(folder)))
    manifest = Manifest.read(folder) if folder.exists() else None
    if manifest is None and folder.exists() and any(folder.iterdir()):
        raise InputError(
            f"{folder} is not a fprimepy deployment (no {MANIFEST}); use an empty or new folder",
            Location(str(folder)),
        )
    return manifest


def _strategy(
    compiled: Any, config: Path, spec_path: Path, semantics: Semantics, verify: bool
) -> tuple[Automaton, bool]:
    from fprimepy.formats import read_automaton
    from fprimepy.synth import solve

    aut_path = config / "strategy.json"
    sources = [
        p
        for p in (spec_path, compiled.project.spec_path, compiled.project.map_path)
        if p is not None
    ]
    newest = max((Path(p).stat().st_mtime for p in sources if Path(p).exists()), default=0.0)
    if aut_path.exists() and aut_path.stat().st_mtime > newest:
        game = compiled.game
        aut = read_automaton(aut_path, env_vars=game.env_vars, sys_vars=game.sys_vars)
        return _with_encoding(aut, game.region_encoding), True
    solution = solve(compiled.game, semantics=semantics)
    if not solution.realizable:
        from fprimepy.synth.diagnosis import diagnose

        diagnosis = diagnose(compiled.game, semantics=semantics)
        raise UnrealizableSpec(
            f"{spec_path}: the specification has no strategy; nothing was generated", diagnosis
        )
    aut = solution.strategy()
    if verify:
        from fprimepy.verify import verify as check

        report = check(compiled.game, aut, semantics=semantics)
        if not report.ok:
            raise InputError(f"{spec_path}: the synthesized strategy failed verification: {report}")
    return aut, False


def _with_encoding(aut: Automaton, encoding: Any) -> Automaton:
    if aut.region_encoding is not None or encoding is None:
        return aut
    return Automaton(aut.env_vars, aut.sys_vars, aut.states, aut.initial, encoding, aut.meta)


def _mission_files(
    compiled: Any, aut: Automaton, m: MissionModel, spec_path: Path
) -> dict[str, str]:
    from fprimepy.formats import to_aut_text, to_json

    project = compiled.project
    game = compiled.game
    region_names: dict[str, list[str]] = {}
    if compiled.regions is not None:
        for region, pieces in compiled.regions.mapping.items():
            if "$" in region:
                continue
            for piece in pieces:
                region_names.setdefault(piece, []).append(region)
    assumptions = [
        {
            "text": f"line {c.origin.line}: {c.origin.text}" if c.origin.line else c.origin.text,
            "formula": formula_to_data(c.formula),
        }
        for c in game.env_safety
        if c.origin.kind == "sentence"
    ]
    spec_copy = f"config/{spec_path.name}"
    config = {
        "title": m.title,
        "spec": f"{m.name}/{spec_copy}",
        "strategy": "config/strategy.json",
        "sensors": list(project.sensors),
        "actions": list(project.action_names),
        "kinds": {a.name: a.kind for a in project.actions},
        "customs": list(project.customs),
        "region_names": region_names,
        "assumptions": assumptions,
        "policy": "hold",
        "semantics": project.options.semantics,
    }
    files = {
        f"{m.name}/__init__.py": f'"""The {m.title} mission (generated by `fprimepy generate`)."""\n',
        f"{m.name}/mission.py": mission_module(m),
        f"{m.name}/actions/__init__.py": f'"""{m.title}\'s actions: user code, one module per action."""\n',
        f"{m.name}/config/mission.json": json.dumps(config, indent=2) + "\n",
        f"{m.name}/config/strategy.aut": to_aut_text(aut),
        f"{m.name}/config/strategy.json": to_json(aut) + "\n",
    }
    for source in (spec_path, project.spec_path, project.map_path):
        if source is not None and Path(source).exists():
            files[f"{m.name}/config/{Path(source).name}"] = Path(source).read_text(encoding="utf-8")
    if compiled.decomposition is not None:
        from fprimepy.maps.export import decomposition_to_dict

        files[f"{m.name}/config/decomposition.json"] = (
            json.dumps(decomposition_to_dict(compiled.decomposition), indent=1) + "\n"
        )
    return files


def generate(
    spec: Path,
    folder: Path,
    *,
    mode: Mode = "overwrite",
    title: str | None = None,
    autostart: float | None = None,
    verify: bool = True,
    log: Callable[[str], None] = lambda _: None,
    before_write: Callable[[MissionEntry, tuple[tuple[str, str], ...]], None] | None = None,
) -> GenerationResult:
    """Generate (``overwrite`` / ``append``) the deployment of ``spec`` in ``folder``.

    ``before_write(entry, actions)`` sees the mission (its title, sensors, ``(action, kind)`` pairs)
    before anything is written, and may
    refuse it by raising :class:`~fprimepy.errors.InputError` (the CLI checks a scenario's robots).

    Raises:
        InputError: bad specification, a folder that is not a deployment, a colliding mission name.
        UnrealizableSpec: the specification has no strategy (its ``diagnosis`` says why).
    """
    from fprimepy.spec import compile_path

    if mode == "clean":
        return clean(folder)
    manifest = check_folder(folder) or Manifest()
    compiled = compile_path(spec)
    project = compiled.project
    name = _identifier(project.name, str(spec))
    if mode == "append" and manifest.mission(name) is not None:
        raise InputError(
            f"mission {name!r} is already in {folder}; rename the mission or use --mode overwrite",
            Location(str(spec)),
        )
    if mode == "overwrite":
        old_missions = [m for m in manifest.missions if m.name != name]
        keep: list[MissionEntry] = []
    else:
        old_missions = []
        keep = list(manifest.missions)
    index = len(keep)
    m = MissionModel(
        name,
        title or _title(project.name),
        tuple((a.name, a.kind) for a in project.actions),
        tuple(project.sensors),
        index,
    )
    semantics = project.options.semantics
    aut, reused = _strategy(compiled, folder / name / "config", spec, semantics, verify)
    log(
        f"strategy: {len(aut)} states"
        + (" (reused: newer than the specification)" if reused else "")
    )
    files = _mission_files(compiled, aut, m, spec)
    user = {f"{name}/actions/{a}.py": action_module(m, a, kind) for a, kind in m.actions}

    entry = MissionEntry(
        name, m.title, str(spec), sorted(files), sorted(user), list(project.sensors)
    )
    new = Manifest(
        [*keep, entry],
        [],
        [] if mode == "overwrite" else manifest.links,
        autostart,
        [u for u in manifest.kept_user_code if u not in entry.user],
    )
    if before_write is not None:
        before_write(entry, m.actions)
    result = GenerationResult(folder, name, reused_strategy=reused, states=len(aut))
    # --- nothing has been written so far; now write everything
    for old in old_missions:
        result.removed += _remove(folder, old.generated)
    for rel, text in files.items():
        _write(folder / rel, text)
        result.written.append(rel)
    for rel, text in user.items():
        if (folder / rel).exists():
            result.kept.append(rel)
        else:
            _write(folder / rel, text)
            result.written.append(rel)
    result.written += write_shared(folder, new)
    return result


def write_shared(folder: Path, manifest: Manifest) -> list[str]:
    """(Re)write the topology, the global control module, the links and the manifest."""
    models = [
        MissionModel(e.name, e.title, _actions_of(folder, e), tuple(e.sensors), i)
        for i, e in enumerate(manifest.missions)
    ]
    sensors = list(dict.fromkeys(s for e in manifest.missions for s in e.sensors))
    shared = {
        "topology.yaml": topology_yaml(
            "Mission", models, autostart=manifest.autostart, links=manifest.links
        ),
        "global_control.py": global_control_module(sensors),
    }
    for rel, text in shared.items():
        _write(folder / rel, text)
    _apply_links(folder, manifest)
    manifest.shared = sorted(shared)
    _write(folder / MANIFEST, manifest.to_yaml())
    return sorted(shared)


def record_generated(folder: Path, files: list[str]) -> None:
    """Add files made beside the deployment (e.g. its node split) to what ``clean`` removes."""
    manifest = Manifest.read(folder)
    if manifest is None:
        raise InputError(
            f"{folder} is not a fprimepy deployment (no {MANIFEST})", Location(str(folder))
        )
    manifest.shared = sorted({*manifest.shared, *files})
    _write(folder / MANIFEST, manifest.to_yaml())


def _apply_links(folder: Path, manifest: Manifest) -> None:
    """Write each mission's collaboration signals (sent and received) into its configuration."""
    for entry in manifest.missions:
        path = folder / entry.name / "config" / "mission.json"
        config = json.loads(path.read_text(encoding="utf-8"))
        config["signals"] = [
            {
                "proposition": link["proposition"],
                "name": link["sensor"],
                "index": link["index"],
                "with_region": link["with_region"],
                "on": link["on"],
                "value": link["value"],
            }
            for link in manifest.links
            if link["from_mission"] == entry.title
        ]
        config["signal_sensors"] = {
            link["sensor"]: link["sensor"]
            for link in manifest.links
            if link["to_mission"] == entry.title
        }
        _write(path, json.dumps(config, indent=2) + "\n")


def _actions_of(folder: Path, entry: MissionEntry) -> tuple[tuple[str, str], ...]:
    config = json.loads(
        (folder / entry.name / "config" / "mission.json").read_text(encoding="utf-8")
    )
    return tuple((a, config["kinds"][a]) for a in config["actions"])


def clean(folder: Path) -> GenerationResult:
    """Remove every file the generator made; user code (actions) and other files stay."""
    manifest = check_folder(folder)
    if manifest is None:
        raise InputError(
            f"{folder} is not a fprimepy deployment (no {MANIFEST})", Location(str(folder))
        )
    result = GenerationResult(folder, "")
    for mission in manifest.missions:
        result.removed += _remove(folder, mission.generated)
        result.kept += [u for u in mission.user if (folder / u).exists()]
    result.kept += [u for u in manifest.kept_user_code if (folder / u).exists()]
    result.removed += _remove(folder, manifest.shared)
    # the manifest stays, listing only the user code, so that `generate` can take the folder again
    _write(folder / MANIFEST, Manifest(kept_user_code=sorted(set(result.kept))).to_yaml())
    return result


def _write(path: Path, text: str) -> None:
    write_atomic(path, text)


def _remove(folder: Path, files: list[str]) -> list[str]:
    removed = []
    for rel in files:
        path = folder / rel
        if path.exists():
            path.unlink()
            removed.append(rel)
    for rel in sorted({str(Path(r).parent) for r in files}, key=len, reverse=True):
        d = folder / rel
        while (
            d != folder
            and d.exists()
            and d.is_dir()
            and not any(p for p in d.iterdir() if p.name != "__pycache__")
        ):
            shutil.rmtree(d)
            d = d.parent
    return removed
