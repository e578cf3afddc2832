"""The repository runs anywhere: no file names a path of one machine, and the shared corpus is
found beside the checkout (or through ``$FPRIMEPY_SHARED``), its absence said in the skip reason
and, in CI, a failure."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.shared import ROOT, need, shared_folder, shared_glob, shared_path

# An absolute path of a machine's layout (this one's work folder, a home folder, the root user's
# folder, a job folder): at the start of a line, or after a space, a quote, a bracket, "=", or a
# "\n" written in a string. A URL's path (".../work/...") is not one.
ABSOLUTE = re.compile(
    r"""(?:^|(?<=[\s"'`(\[{=,])|(?<=\\n))/(?:work|root|home|Users|tmp/bash_jobs)/"""
)


def _files() -> list[str]:
    """Every file of the repository that git does not ignore (tracked, or new and not ignored)."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout: the repository's files are not known")
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.decode()
    return [name for name in listed.split("\0") if name]


def absolute_paths(text: str) -> list[int]:
    """The line numbers (1-based) of ``text`` that name an absolute path of a machine."""
    return [n for n, line in enumerate(text.splitlines(), 1) if ABSOLUTE.search(line)]


def test_no_file_of_the_repository_names_an_absolute_path_of_a_machine() -> None:
    found = []
    for name in _files():
        path = ROOT / name
        if not path.is_file():  # deleted in the work tree, or a submodule
            continue
        data = path.read_bytes()
        if b"\0" in data[:8192]:  # binary
            continue
        text = data.decode("utf-8", errors="replace")
        found += [f"{name}:{n}: {text.splitlines()[n - 1].strip()}" for n in absolute_paths(text)]
    assert found == [], "absolute paths of one machine (use tests/shared.py):\n" + "\n".join(found)


@pytest.mark.parametrize(
    "line",
    # written in two pieces, so that this file does not name them
    [
        'CORPUS = Path("' + "/" + 'work/shared/corpus/gr1")',
        "/" + "root/.pyenv/versions/3.11.7/bin/python",
        "see /" + "home/alice/shared",
        '"RegionFile:\\n/' + 'work/shared/corpus/ltlmop/firefighting/"',
    ],
)
def test_an_absolute_path_of_a_machine_is_found(line: str) -> None:
    assert absolute_paths(line) == [1]


@pytest.mark.parametrize(
    "line",
    ["https://example.org/work/page", "../shared/corpus/ltlmop", "tests/work/x", "~/work/x"],
)
def test_a_relative_path_or_a_url_is_not_an_absolute_path(line: str) -> None:
    assert absolute_paths(line) == []


def test_the_shared_folder_is_beside_the_checkout_by_default(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.delenv("FPRIMEPY_SHARED", raising=False)
    beside = ROOT.parent / "shared"
    assert shared_folder() == (beside if beside.is_dir() else None)


def test_fprimepy_shared_names_the_shared_folder(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    (tmp_path / "corpus" / "gr1").mkdir(parents=True)
    (tmp_path / "corpus" / "gr1" / "a.slugsin").write_text("[INPUT]\n")
    monkeypatch.setenv("FPRIMEPY_SHARED", str(tmp_path))
    assert shared_folder() == tmp_path
    assert shared_path("corpus", "gr1") == tmp_path / "corpus" / "gr1"
    assert shared_glob("corpus/gr1", "*.slugsin") == [tmp_path / "corpus" / "gr1" / "a.slugsin"]
    assert need("corpus/gr1") == tmp_path


def test_an_absent_shared_folder_skips_saying_what_and_where(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("FPRIMEPY_SHARED", str(tmp_path / "nowhere"))
    monkeypatch.delenv("CI", raising=False)
    assert shared_folder() is None
    assert len(shared_glob("corpus/ltlmop", "*/*.spec")) == 1  # a placeholder, not no test
    with pytest.raises(pytest.skip.Exception) as info:
        need("corpus/ltlmop")
    message = str(info.value)
    assert "corpus/ltlmop" in message and str(tmp_path / "nowhere") in message


def test_a_missing_part_of_the_shared_folder_is_named(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("FPRIMEPY_SHARED", str(tmp_path))
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="corpus/gr1 absent from the shared folder"):
        need("corpus/gr1")


def test_in_ci_an_absent_corpus_is_a_failure(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("FPRIMEPY_SHARED", str(tmp_path / "nowhere"))
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI needs the shared corpus: corpus"):
        need("corpus")
