"""``fprimepy completion``: scripts made from the real parser that bash runs and completes with."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

BASH = shutil.which("bash")


def _script(shell: str) -> str:
    done = subprocess.run(
        [sys.executable, "-m", "fprimepy.cli", "completion", shell],
        capture_output=True,
        text=True,
        check=True,
        timeout=60,
    )
    return done.stdout


@pytest.fixture(scope="module")
def bash_script() -> str:
    return _script("bash")


def _complete(script: str, line: str) -> list[str]:
    """What bash offers at the end of ``line`` (a command line without the cursor's word split)."""
    assert BASH is not None
    words = line.split(" ")
    probe = (
        f"{script}\nCOMP_WORDS=({' '.join(repr(w) for w in words)}); "
        f"COMP_CWORD={len(words) - 1}; COMP_LINE={line!r}; COMP_POINT={len(line)}; "
        '_shtab_fprimepy; printf "%s\\n" "${COMPREPLY[@]}"'
    )
    done = subprocess.run([BASH, "-c", probe], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return [w.strip() for w in done.stdout.splitlines() if w.strip()]


@pytest.mark.skipif(BASH is None, reason="bash is not installed")
def test_bash_completes_verbs_sub_verbs_and_options(bash_script: str) -> None:
    assert _complete(bash_script, "fprimepy gen") == ["generate"]
    assert _complete(bash_script, "fprimepy fpp pro") == ["project"]
    assert "--virtual-time" in _complete(bash_script, "fprimepy run --vir")


def test_zsh_script_is_a_compdef_for_fprimepy() -> None:
    script = _script("zsh")
    assert script.startswith("#compdef fprimepy")
    assert "generate" in script
