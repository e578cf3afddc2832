"""The layers of ``docs/design.md`` as an import contract over ``fprimepy/`` (with ``components/``).

Every import counts: at module level, under ``TYPE_CHECKING`` and inside functions. A layer is a
package of ``fprimepy`` (``fprimepy.core``, ``fprimepy.spec``, ...), the façade ``fprimepy`` itself,
or ``fprimepy.components`` (the on-board components, ``components/`` in the repository). The rules:

* the bottom layers import only what is listed for them in :data:`ONLY` (``core`` nothing of ours
  but ``errors``/``files``/``reading``, ``logic`` nothing but ``errors``, ``formats`` and ``maps``
  only ``logic``, ``spec``, ``synth`` and ``verify`` only ``logic`` and ``formats``, so never
  each other, ...);
* the rest never import what :data:`NEVER` lists (``gds``, ``sim``, ``fpp``, ``transport`` not
  each other nor the front end, solver and generator; on-board components not the ground system;
  library code not ``cli``);
* the component library is imported as installed, ``fprimepy.components`` (``plain``: the
  repository's ``components/`` folder is linked there and never imported by its own name);
* outside ``cli``, whose verbs import lazily to start fast, the front end, solver, checker and
  generator are imported at module level, not hidden inside a function (:data:`HIDDEN`).

:data:`KNOWN` lists today's exceptions, each to be removed by a restructuring of issue #11; the
contract fails on any other violation, and on an exception that is no longer needed.
"""

from __future__ import annotations

import ast
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

_BASE = {"fprimepy.errors", "fprimepy.files", "fprimepy.reading", "fprimepy.version"}

#: layer -> the only layers of ours it may import (besides itself)
ONLY: dict[str, set[str]] = {
    "fprimepy.errors": set(),
    "fprimepy.version": set(),
    "fprimepy.files": {"fprimepy.errors"},
    "fprimepy.reading": {"fprimepy.errors"},
    "fprimepy.core": _BASE,
    "fprimepy.logic": {"fprimepy.errors"},
    "fprimepy.formats": _BASE | {"fprimepy.logic"},
    "fprimepy.spec": _BASE | {"fprimepy.logic", "fprimepy.formats"},
    "fprimepy.maps": _BASE | {"fprimepy.logic"},
    "fprimepy.synth": _BASE | {"fprimepy.logic", "fprimepy.formats"},
    "fprimepy.verify": _BASE | {"fprimepy.logic", "fprimepy.formats"},
    "fprimepy.topology": _BASE | {"fprimepy.core"},
    # the one door to the front end, the solver and the checker
    "fprimepy.pipeline": _BASE
    | {"fprimepy.logic", "fprimepy.formats", "fprimepy.maps", "fprimepy.spec", "fprimepy.synth"}
    | {"fprimepy.verify"},
    "fprimepy": _BASE | {"fprimepy.core", "fprimepy.topology"},
}

_RUNTIME = {"fprimepy.gds", "fprimepy.sim", "fprimepy.fpp", "fprimepy.transport"}
_PIPELINE = {"fprimepy.spec", "fprimepy.synth", "fprimepy.verify", "fprimepy.codegen"}
_CLI = "fprimepy.cli"

#: layer -> layers it must never import (every layer but ``cli`` never imports ``cli``)
NEVER: dict[str, set[str]] = {
    # the runtime packages depend on core/topology (and the data of logic/maps), not on each
    # other, and not on the front end, the solver or the generator
    **{layer: (_RUNTIME - {layer}) | _PIPELINE for layer in _RUNTIME},
    # the generator writes deployments; it does not run them, and reaches the front end, the
    # solver and the checker through the pipeline
    "fprimepy.codegen": _RUNTIME | {"fprimepy.spec", "fprimepy.synth", "fprimepy.verify"},
    # on-board components do not import the ground system
    "fprimepy.components": {"fprimepy.gds"},
}

#: layers whose function-local import outside ``cli`` hides a pipeline edge
HIDDEN = {"fprimepy.maps", "fprimepy.pipeline", *_PIPELINE}

#: today's exceptions: (importing module, imported layer, rule); none are left (issue #11)
KNOWN: set[tuple[str, str, str]] = set()


@dataclass(frozen=True, order=True)
class Violation:
    module: str
    line: int
    imported: str
    rule: str  # "only", "never", "cli", "hidden" or "plain" (the uninstalled name ``components``)

    @property
    def key(self) -> tuple[str, str, str]:
        return self.module, layer_of(self.imported), self.rule

    def __str__(self) -> str:
        return f"{self.module}:{self.line} imports {self.imported} ({self.rule})"


def layer_of(module: str) -> str:
    parts = module.split(".")
    return ".".join(parts[:2])


def _python_files(top: Path) -> list[Path]:
    """The ``.py`` files under ``top``, through the ``fprimepy/components`` link to ``components/``."""
    return sorted(
        Path(folder, name)
        for folder, _, names in os.walk(top, followlinks=True)
        for name in names
        if name.endswith(".py")
    )


def sources() -> dict[str, str]:
    """Every module of ``fprimepy/`` and ``components/`` by its dotted name."""
    found = {}
    for top in ("fprimepy",):
        for path in _python_files(ROOT / top):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path.read_text(encoding="utf-8")
    return found


def _imports(
    module: str, source: str, is_package: bool, known: set[str]
) -> Iterator[tuple[str, int, bool]]:
    """(imported module, line, inside a function) for every import of ours in ``source``.

    ``from fprimepy import x`` imports the module ``fprimepy.x`` when it is one of ``known``, and
    otherwise a name of the façade ``fprimepy``.
    """
    package = module if is_package else module.rpartition(".")[0]

    def visit(node: ast.AST, local: bool) -> Iterator[tuple[str, int, bool]]:
        for child in ast.iter_child_nodes(node):
            inner = local or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda)
            if isinstance(child, ast.Import):
                for alias in child.names:
                    yield alias.name, child.lineno, inner
            elif isinstance(child, ast.ImportFrom):
                target = child.module or ""
                if child.level:
                    parts = package.split(".")
                    base = parts[: len(parts) - child.level + 1]
                    target = ".".join([*base, *([target] if target else [])])
                for alias in child.names:
                    name = f"{target}.{alias.name}"
                    yield (name if name in known else target), child.lineno, inner
            yield from visit(child, inner)

    for imported, line, local in visit(ast.parse(source), False):
        if imported.split(".")[0] in ("fprimepy", "components"):  # plain ``components``: "only"
            yield imported, line, local


def violations(modules: Mapping[str, str], packages: set[str] | None = None) -> list[Violation]:
    """The violations of the contract by ``modules`` (dotted name -> source)."""
    packages = packages if packages is not None else _packages()
    known = set(MODULES) | set(modules)
    found = []
    for module, source in modules.items():
        here = layer_of(module)
        for target, line, local in _imports(module, source, module in packages, known):
            there = layer_of(target)
            if target.split(".")[0] == "components":
                found.append(Violation(module, line, target, "plain"))
            if there == here:
                continue
            if there == _CLI:
                found.append(Violation(module, line, target, "cli"))
            if here in ONLY and there not in ONLY[here]:
                found.append(Violation(module, line, target, "only"))
            if there in NEVER.get(here, set()):
                found.append(Violation(module, line, target, "never"))
            if local and here != _CLI and there in HIDDEN:
                found.append(Violation(module, line, target, "hidden"))
    return sorted(found)


def _packages() -> set[str]:
    return {
        ".".join(p.parent.relative_to(ROOT).parts)
        for top in ("fprimepy",)
        for p in _python_files(ROOT / top)
        if p.name == "__init__.py"
    }


MODULES = sources()
FOUND = violations(MODULES)


def test_no_import_breaks_the_layers_but_the_known_exceptions_of_issue_11() -> None:
    new = [str(v) for v in FOUND if v.key not in KNOWN]
    assert new == [], "imports against the layers of docs/design.md:\n" + "\n".join(new)


def test_every_known_exception_is_still_needed() -> None:
    fixed = KNOWN - {v.key for v in FOUND}
    assert fixed == set(), f"no longer violated: remove from KNOWN: {sorted(fixed)}"


def test_the_contract_sees_every_module() -> None:
    assert {"fprimepy.core.component", "fprimepy.components.svc.sequencer", "fprimepy.cli"} <= set(
        MODULES
    )
    assert len(MODULES) > 150


@pytest.mark.parametrize(
    "line",
    [
        "import fprimepy.gds.sequence",
        "from fprimepy.gds.dictionary import Dictionary",
        "from fprimepy.gds import sequence",
        "from fprimepy import gds",
        "def f():\n    from fprimepy.gds.sequence import load_sequence",
    ],
)
def test_the_sequencer_importing_the_ground_system_breaks_the_contract(line: str) -> None:
    name = "fprimepy.components.svc.sequencer"
    found = violations({name: MODULES[name] + "\n" + line + "\n"})
    assert [(v.module, layer_of(v.imported), v.rule) for v in found] == [
        (name, "fprimepy.gds", "never")
    ]


@pytest.mark.parametrize(
    ("module", "line", "rule"),
    [
        ("fprimepy.core.model", "from fprimepy.topology import Topology", "only"),
        ("fprimepy.logic.game", "from fprimepy.core.types import U8", "only"),
        ("fprimepy.synth.solver", "from fprimepy.verify import verify", "only"),
        ("fprimepy.verify.check", "from ..synth import solve", "only"),
        ("fprimepy.gds.codec", "import fprimepy.transport", "never"),
        ("fprimepy.transport.link", "from fprimepy.sim.world import World", "never"),
        ("fprimepy.codegen.team", "from fprimepy.cli import main", "cli"),
        ("fprimepy.topology.build", "def f():\n    from fprimepy.core import clock", "none"),
        ("fprimepy.gds.session", "def f():\n    from fprimepy.spec import compile_path", "never"),
        ("fprimepy.sim.runner", "from components.svc import PrmDb", "plain"),
        ("fprimepy.components.mission.executor", "import components.mission.ports", "plain"),
    ],
)
def test_each_rule_is_checked(module: str, line: str, rule: str) -> None:
    found = violations({module: line + "\n"}, packages=set())
    rules = {v.rule for v in found}
    if rule == "none":
        assert found == []
    else:
        assert rule in rules, found
