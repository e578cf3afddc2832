"""The F Prime framework and tools the C++ tests build with, and the builds they share.

The framework is ``$FPRIME_ROOT`` or ``fprime`` in the shared folder (``../shared`` beside the
checkout, or ``$FPRIMEPY_SHARED``); its tools are in ``$FPRIME_VENV`` or ``.venv-fprime`` (``make .venv-fprime``). Without them the build tests are
skipped, saying why, except in CI (``CI=true``) where they fail. One project (the ResCap
mission plus the reference topology's demo components) is generated and built once per session,
in build/fprime-cpp: an F Prime build takes minutes, a rebuild of unchanged files seconds.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

from fprimepy.codegen import generate
from fprimepy.fpp.project import fprime_project, write_project
from fprimepy.topology import load_topology
from tests.shared import shared_folder

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "topologies" / "ref.yaml"
RESCAP_SPEC = ROOT / "specs" / "rescap" / "rescap.yaml"
CACHE = ROOT / "build" / "fprime-cpp"  # build/ is not versioned


@dataclass(frozen=True)
class FprimeTools:
    root: Path  # the framework
    bin: Path  # fprime-util, fpp-*, fprime-gds, fprime-cli

    def env(self) -> dict[str, str]:
        return {**os.environ, "PATH": f"{self.bin}{os.pathsep}{os.environ.get('PATH', '')}"}


@dataclass(frozen=True)
class Build:
    project: Path
    deployment: Path
    binary: Path
    dictionary: Path
    generate_s: float
    build_s: float


def _missing(reason: str) -> None:
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI must build against F Prime, but {reason}")
    pytest.skip(reason)


def find_framework() -> Path | None:
    env = os.environ.get("FPRIME_ROOT")
    shared = shared_folder()
    candidates = [Path(env)] if env else [shared / "fprime"] if shared is not None else []
    for c in candidates:
        if (c / "cmake" / "FPrime.cmake").is_file():
            return c.resolve()
    return None


@pytest.fixture(scope="session")
def fprime_root() -> Path:
    root = find_framework()
    if root is None:
        _missing("no F Prime framework: set FPRIME_ROOT or put F Prime v3.5 at ../shared/fprime")
    assert root is not None
    return root


@pytest.fixture(scope="session")
def fprime_tools(fprime_root: Path) -> FprimeTools:
    venv = Path(os.environ.get("FPRIME_VENV", ROOT / ".venv-fprime"))
    if not (venv / "bin" / "fprime-util").is_file():
        _missing(f"no F Prime tools at {venv}: run `make .venv-fprime` (or set FPRIME_VENV)")
    for tool in ("cmake", "g++", "make"):
        if shutil.which(tool) is None:
            _missing(f"{tool} is not installed")
    return FprimeTools(fprime_root, venv / "bin")


def build_project(tools: FprimeTools, topology: Path, folder: Path) -> Build:
    project = fprime_project(load_topology(topology), tools.root, folder)
    write_project(project, folder)
    deployment = folder / project.deployment
    began = generated = time.monotonic()
    steps = [["build", "-j2"]]
    if not (folder / "build-fprime-automatic-native").is_dir():
        steps.insert(0, ["generate"])
    for args in steps:
        run = subprocess.run(
            ["fprime-util", *args],
            cwd=deployment,
            env=tools.env(),
            capture_output=True,
            text=True,
            timeout=1200,
            check=False,
        )
        if run.returncode != 0:
            tail = "\n".join((run.stdout + run.stderr).splitlines()[-40:])
            pytest.fail(f"fprime-util {' '.join(args)} failed in {deployment}:\n{tail}")
        if args == ["generate"]:
            generated = time.monotonic()
    built = time.monotonic()
    artifacts = folder / "build-artifacts" / "Linux" / project.deployment
    (dictionary,) = (artifacts / "dict").glob("*TopologyDictionary.json")
    return Build(
        folder,
        deployment,
        artifacts / "bin" / project.deployment,
        dictionary,
        generated - began,
        built - generated,
    )


@pytest.fixture(scope="session")
def rescap_deployment(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A generated ResCap deployment, plus ``combined.yaml``: the same topology with the
    reference topology's demo components added (user components: C++ skeletons)."""
    folder = tmp_path_factory.mktemp("rescap-cpp")
    generate(RESCAP_SPEC, folder, title="ResCap", autostart=1.0)
    spec = yaml.safe_load((folder / "topology.yaml").read_text(encoding="utf-8"))
    ref = yaml.safe_load(REF.read_text(encoding="utf-8"))
    for i, name in enumerate(("signalGen", "recorder", "counter")):
        spec["instances"][name] = {**ref["instances"][name], "base_id": 0x20000 + 0x100 * i}
    spec["connections"] += [
        "rateGroup1.RateGroupMemberOut[1] -> signalGen.schedIn",
        "rateGroup1.RateGroupMemberOut[2] -> recorder.schedIn",
        "rateGroup1.RateGroupMemberOut[3] -> counter.schedIn",
        "signalGen.valueOut -> recorder.valueIn",
    ]
    (folder / "combined.yaml").write_text(yaml.safe_dump(spec, sort_keys=False), encoding="utf-8")
    return folder


@pytest.fixture(scope="session")
def mission_build(fprime_tools: FprimeTools, rescap_deployment: Path) -> Build:
    """The combined project, built once; kept in build/fprime-cpp so later runs build
    incrementally (the generated files are rewritten only when they change)."""
    return build_project(fprime_tools, rescap_deployment / "combined.yaml", CACHE / "mission")
