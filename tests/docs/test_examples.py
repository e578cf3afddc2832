"""Every fenced example of README.md and docs/ is exercised: run, or parsed by the real parser.

* ``python`` blocks compile; ``yaml`` blocks load; ``sh`` blocks split into commands, and every
  ``fprimepy ...`` command parses with fprimepy's own argument parser (a renamed option or verb
  fails here), every ``make X`` names a target of the Makefile;
* the blocks of "The runtime in five minutes", saved as the text says (``mypkg/gain.py`` and
  ``gain.yaml``), pass ``fprimepy check`` and ``fprimepy run --duration 3``.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

from fprimepy.cli import build_parser
from tests.shared import ROOT

DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]

_FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


@dataclass(frozen=True)
class Block:
    file: Path
    line: int
    language: str
    text: str
    section: str

    def __str__(self) -> str:
        return f"{self.file.relative_to(ROOT)}:{self.line} ({self.language})"


def blocks() -> list[Block]:
    found = []
    for doc in DOCUMENTS:
        text = doc.read_text(encoding="utf-8")
        for m in _FENCE.finditer(text):
            before = text[: m.start()]
            heading = re.findall(r"^#+ (.*)$", before, re.M)
            found.append(
                Block(
                    doc,
                    before.count("\n") + 1,
                    m.group(1),
                    m.group(2),
                    heading[-1] if heading else "",
                )
            )
    return found


BLOCKS = blocks()


def _commands(script: str) -> list[list[str]]:
    """The simple commands of a shell block: continuation lines joined, comments, ``&``, ``&&``,
    ``;`` and ``|`` split, leading ``VAR=value`` and ``cd DIR`` dropped."""
    joined = script.replace("\\\n", " ")
    commands = []
    for line in joined.splitlines():
        words = shlex.split(line, comments=True)
        current: list[str] = []
        for word in [*words, ";"]:
            if word in (";", "&", "&&", "||", "|"):
                while current and re.fullmatch(r"[A-Z_]+=.*", current[0]):
                    current.pop(0)
                if current and current[0] != "cd":
                    commands.append(current)
                current = []
            elif word.endswith("&") and not word.endswith("\\&"):
                current.append(word[:-1])
                commands.append(current)
                current = []
            else:
                current.append(word)
    return commands


def _make_targets() -> set[str]:
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    return set(re.findall(r"^([a-z][\w-]*):", makefile, re.M))


def test_the_documents_have_examples_in_every_language_checked() -> None:
    assert {b.language for b in BLOCKS} <= {"python", "yaml", "sh", "text", ""}
    assert sum(b.language == "sh" for b in BLOCKS) >= 5


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.language == "python"], ids=str)
def test_python_examples_compile(block: Block) -> None:
    compile(block.text, str(block), "exec")


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.language == "yaml"], ids=str)
def test_yaml_examples_load(block: Block) -> None:
    assert yaml.safe_load(block.text) is not None


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.language == "sh"], ids=str)
def test_shell_examples_use_verbs_options_and_targets_that_exist(block: Block) -> None:
    parser = build_parser()
    targets = _make_targets()
    for words in _commands(block.text):
        if words[0] == "fprimepy":
            try:
                parser.parse_args(words[1:])
            except SystemExit as stop:
                pytest.fail(f"{block}: `{shlex.join(words)}` does not parse (exit {stop.code})")
        elif words[0] == "make":
            missing = [t for t in words[1:] if "=" not in t and t not in targets]
            assert missing == [], f"{block}: make targets not in the Makefile: {missing}"


def test_the_five_minute_runtime_runs_as_written(tmp_path: Path) -> None:
    section = [b for b in BLOCKS if b.section == "The runtime in five minutes"]
    python = [b for b in section if b.language == "python"]
    topology = [b for b in section if b.language == "yaml"]
    assert len(python) == 1 and len(topology) == 1
    (tmp_path / "mypkg").mkdir()
    (tmp_path / "mypkg" / "__init__.py").write_text("")
    (tmp_path / "mypkg" / "gain.py").write_text(python[0].text)
    (tmp_path / "gain.yaml").write_text(topology[0].text)
    cli = [sys.executable, "-m", "fprimepy.cli"]
    check = subprocess.run(
        [*cli, "check", "gain.yaml"], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert check.returncode == 0, check.stderr
    assert "9 instances" in check.stdout
    run = subprocess.run(
        [*cli, "run", "gain.yaml", "--duration", "3"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert "deployment GainDemo stopped cleanly" in run.stdout
    assert "HandlerFault" not in run.stdout


def test_a_renamed_option_in_an_example_is_caught() -> None:
    script = "cd dep && FOO=1 fprimepy run t.yaml --no-such-option &\nfprimepy check t.yaml # ok\n"
    commands = _commands(script)
    assert commands == [
        ["fprimepy", "run", "t.yaml", "--no-such-option"],
        ["fprimepy", "check", "t.yaml"],
    ]
    block = Block(ROOT / "README.md", 1, "sh", script, "")
    with pytest.raises(pytest.fail.Exception, match="--no-such-option"):
        test_shell_examples_use_verbs_options_and_targets_that_exist(block)
