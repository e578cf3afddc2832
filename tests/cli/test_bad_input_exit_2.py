"""The worst inputs of issue #14 through the real command line: exit 2, one ``error:`` line (with
the offending line, shortened, and a caret under it), never a traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.gds.gdskit import REF
from tests.hostile import BILLION_LAUGHS

PROJECT = "name: p\nsensors: [s]\nactions: [a]\nspecification: spec.txt\n"


def _spec(folder: Path, sentences: bytes) -> list[str]:
    (folder / "p.yaml").write_text(PROJECT)
    (folder / "spec.txt").write_bytes(b"Env starts with false\n" + sentences + b"\n")
    return ["spec", "check", str(folder / "p.yaml")]


def _topology(folder: Path, text: bytes) -> list[str]:
    (folder / "t.yaml").write_bytes(text)
    return ["check", str(folder / "t.yaml")]


def _sequence(folder: Path, text: bytes) -> list[str]:
    (folder / "s.seq").write_bytes(text)
    return ["seq", "check", str(folder / "s.seq"), str(REF)]


REF_BYTES = REF.read_bytes()
CASES = {
    "spec-not-utf8": lambda d: _spec(d, b"Always a \xff"),
    "spec-nul": lambda d: _spec(d, b"Always a\x00"),
    "spec-600-nots": lambda d: _spec(d, b"Always " + b"not " * 600 + b"a"),
    "spec-cyclic-groups": lambda d: _spec(d, b"Group g1 is g2\nGroup g2 is g1\nDo all g1"),
    "spec-30kb-line": lambda d: _spec(d, b"Always " + b"a and " * 5000 + b"nonexistent"),
    "topology-brackets": lambda d: _topology(d, b"[" * 10_000),
    "topology-billion-laughs": lambda d: _topology(d, BILLION_LAUGHS.encode()),
    "topology-class-dots": lambda d: _topology(
        d, REF_BYTES.replace(b"fprimepy.components.svc.CommandDispatcher", b"..x")
    ),
    "topology-base-id": lambda d: _topology(
        d, REF_BYTES.replace(b"base_id: 0x1200", b"base_id: 0x100000000")
    ),
    "sequence-5000-digits": lambda d: _sequence(d, b"R" + b"9" * 5000 + b" cmdDisp.CMD_NO_OP\n"),
    "sequence-year-0": lambda d: _sequence(d, b"0000-001T00:00:00 cmdDisp.CMD_NO_OP\n"),
    "sequence-not-utf8": lambda d: _sequence(d, b"R1 cmdDisp.CMD_NO_OP \xfe\n"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_worst_inputs_exit_2_with_one_short_error(case: str, tmp_path: Path) -> None:
    argv = CASES[case](tmp_path)
    done = subprocess.run(
        [sys.executable, "-m", "fprimepy.cli", *argv],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
        check=False,
    )
    assert "Traceback" not in done.stderr, done.stderr
    assert done.returncode == 2, done.stderr
    lines = done.stderr.splitlines()
    assert [line for line in lines if line.startswith("error: ")] == lines[:1], done.stderr
    assert 1 <= len(lines) <= 3 and all(len(line) <= 400 for line in lines), done.stderr
    assert done.stdout == ""
