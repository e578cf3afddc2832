"""What ``pip install .`` puts in site-packages: ``fprimepy`` with its component library, nothing else.

The repository keeps the component library in its top-level ``components/`` folder, linked as
``fprimepy/components``; the wheel must carry it as ``fprimepy.components`` and must not carry a
plain ``components`` package (it would collide with any other distribution's, or the user's own).
The wheel is built from a copy of the working tree and run from a folder outside the checkout,
ahead of the project's editable install on ``sys.path``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tests.shared import ROOT

pytestmark = pytest.mark.slow


def _tracked_tree(dest: Path) -> Path:
    """The checkout's files as git sees them (tracked and new, not ignored), links kept as links."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.split(b"\0")
    for raw in filter(None, listed):
        name = raw.decode()
        source, target = ROOT / name, dest / name
        if not source.exists() and not source.is_symlink():
            continue  # deleted in the working tree, not yet in git
        target.parent.mkdir(parents=True, exist_ok=True)
        if source.is_symlink():
            target.symlink_to(os.readlink(source))
        else:
            shutil.copy2(source, target)
    return dest


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tree = _tracked_tree(tmp_path_factory.mktemp("tree"))
    out = tmp_path_factory.mktemp("wheel")
    pip = [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation"]
    subprocess.run(
        [*pip, "-w", str(out), str(tree)],
        check=True,
        capture_output=True,
    )
    (built,) = out.glob("fprimepy-*.whl")
    return built


@pytest.fixture(scope="module")
def installed(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel unpacked as site-packages would hold it."""
    site = tmp_path_factory.mktemp("site")
    with zipfile.ZipFile(wheel) as z:
        z.extractall(site)
    return site


def _python(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300
    )


def test_the_wheel_holds_fprimepy_with_its_components_and_no_other_top_level_package(
    wheel: Path,
) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert {t for t in tops if not t.endswith(".dist-info")} == {"fprimepy"}
    assert "fprimepy/components/svc/dispatcher.py" in names
    assert "fprimepy/components/mission/executor.py" in names
    assert "fprimepy/spec/structured_english.lark" in names
    assert not any(n.startswith("components/") for n in names)


def test_outside_the_repository_components_is_not_importable_but_fprimepy_components_is(
    installed: Path, tmp_path: Path
) -> None:
    found = _python(
        installed, tmp_path, "-c", "import fprimepy.components.svc as s; print(s.__file__)"
    )
    assert found.returncode == 0, found.stderr
    assert found.stdout.strip().startswith(str(installed))
    plain = _python(installed, tmp_path, "-c", "import components")
    assert plain.returncode == 1
    assert "ModuleNotFoundError: No module named 'components'" in plain.stderr


def test_the_readme_topology_and_a_generated_mission_run_from_the_wheel(
    installed: Path, tmp_path: Path
) -> None:
    cli = ("-m", "fprimepy.cli")
    ref = str(ROOT / "topologies" / "ref.yaml")
    check = _python(installed, tmp_path, *cli, "check", ref)
    assert check.returncode == 0, check.stderr
    assert "11 instances, 57 connections" in check.stdout
    run = _python(installed, tmp_path, *cli, "run", ref, "--virtual-time", "--duration", "5")
    assert run.returncode == 0, run.stderr
    spec = str(ROOT / "specs" / "rescap" / "rescap.yaml")
    gen = _python(
        installed,
        tmp_path,
        *cli,
        "generate",
        spec,
        "-d",
        "dep",
        "--title",
        "ResCap",
        "--autostart",
        "1",
    )
    assert gen.returncode == 0, gen.stderr
    assert (
        "fprimepy.components.svc.CommandDispatcher" in (tmp_path / "dep/topology.yaml").read_text()
    )
    mission = _python(
        installed, tmp_path, *cli, "run", "dep/topology.yaml", "--virtual-time", "--duration", "40"
    )
    assert mission.returncode == 0, mission.stderr
    assert "SHOW_TRANSITION" in mission.stdout
