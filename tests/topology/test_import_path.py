"""The modules a topology names are imported from the installed packages and the topology's own
folder; the current directory only when asked for (``-I .``), so that running a topology from an
untrusted folder does not run that folder's code."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE_MODULE = """\
from pathlib import Path

from fprimepy import PassiveComponent

Path("imported.txt").write_text("here.py was imported")


class Thing(PassiveComponent):
    pass
"""

TOPOLOGY = """\
topology: Here
instances:
  thing: {class: here.Thing, base_id: 0x100}
"""


def _fprimepy(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """The installed ``fprimepy`` script (not ``python -m``, which puts the current directory on
    ``sys.path`` itself), run in ``cwd``."""
    script = Path(sys.executable).with_name("fprimepy")
    return subprocess.run(
        [str(script), *args], cwd=cwd, capture_output=True, text=True, timeout=120, check=False
    )


def _layout(tmp_path: Path) -> tuple[Path, Path]:
    topology = tmp_path / "deployment" / "here.yaml"
    topology.parent.mkdir()
    topology.write_text(TOPOLOGY)
    untrusted = tmp_path / "untrusted"
    untrusted.mkdir()
    (untrusted / "here.py").write_text(HERE_MODULE)
    return topology, untrusted


def test_the_current_directory_is_not_imported_from(tmp_path: Path) -> None:
    topology, untrusted = _layout(tmp_path)
    done = _fprimepy("check", str(topology), cwd=untrusted)
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(f"error: {topology}:3:")
    assert done.stderr.endswith(
        "instance thing: unknown class 'here.Thing' (cannot import here: No module named 'here'); "
        "it is in the current directory, which is searched only with -I .\n"
    )
    assert not (untrusted / "imported.txt").exists()


def test_dash_i_dot_imports_from_the_current_directory(tmp_path: Path) -> None:
    topology, untrusted = _layout(tmp_path)
    done = _fprimepy("check", "-I", ".", str(topology), cwd=untrusted)
    assert done.returncode == 0, done.stderr
    assert "1 instances" in done.stdout
    assert (untrusted / "imported.txt").read_text() == "here.py was imported"


def test_the_topologys_own_folder_is_imported_from(tmp_path: Path) -> None:
    topology, untrusted = _layout(tmp_path)
    (untrusted / "here.py").rename(topology.parent / "here.py")
    done = _fprimepy("check", str(topology), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "imported.txt").exists()


def test_an_import_path_that_is_no_folder_is_bad_input(tmp_path: Path) -> None:
    topology, _ = _layout(tmp_path)
    done = _fprimepy("check", "-I", "nowhere", str(topology), cwd=tmp_path)
    assert (done.returncode, done.stderr) == (
        2,
        "error: -I/--import-path nowhere: no such folder\n",
    )
