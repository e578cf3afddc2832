"""Every fenced example of README.md and docs/ is exercised: run, or parsed by the real parser.

* ``python`` blocks compile; ``yaml`` blocks load; ``sh`` blocks split into commands, and every
  ``fprimepy ...`` command parses with fprimepy's own argument parser (a renamed option or verb
  fails here), every ``make X`` names a target of the Makefile;
* the blocks of "The runtime in five minutes", saved as the text says (``mypkg/gain.py`` and
  ``gain.yaml``), pass ``fprimepy check`` and ``fprimepy run --duration 3``;
* ``json`` blocks load; ``english`` blocks are structured English, checked by
  ``tests/docs/test_language.py``; the example files (``# file: NAME (KIND)``) are loaded by
  ``tests/docs/test_formats.py``;
* ``docs/tutorial.md`` runs as written (slow): its files saved, every ``fprimepy`` command of its
  ``sh`` blocks run in order (the served deployment in the background, on a free port, with the
  one-shot ``fprimepy cmd`` against it; the interactive ``gds`` left out), and every console line
  (``cmd> ...``) of the tutorial and of ``docs/formats/console.md`` executed by the console's own
  :class:`~fprimepy.gds.console.ConsoleState` over the tutorial's deployment: a line the page shows
  refused must be refused with the message shown, any other must be accepted, and a ``help`` answer
  shown under its line must be the console's.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import socket
import subprocess
import sys
import time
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
    assert {b.language for b in BLOCKS} <= {"python", "yaml", "sh", "text", "json", "english", ""}
    assert sum(b.language == "sh" for b in BLOCKS) >= 5


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.language == "python"], ids=str)
def test_python_examples_compile(block: Block) -> None:
    compile(block.text, str(block), "exec")


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.language == "yaml"], ids=str)
def test_yaml_examples_load(block: Block) -> None:
    assert yaml.safe_load(block.text) is not None


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.language == "json"], ids=str)
def test_json_examples_load(block: Block) -> None:
    assert json.loads(block.text) is not None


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


# ----------------------------------------------------------------------------- the tutorial

TUTORIAL = ROOT / "docs" / "tutorial.md"
CONSOLE_PAGE = ROOT / "docs" / "formats" / "console.md"
SERVED = "127.0.0.1:50050"  # the address the tutorial serves on


def _tutorial_files(folder: Path) -> list[str]:
    names = []
    for b in BLOCKS:
        head = re.match(r"#\s*file:\s*(\S+)", b.text)
        if b.file == TUTORIAL and head:
            (folder / head.group(1)).write_text(b.text, encoding="utf-8")
            names.append(head.group(1))
    return names


def _free_address() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"127.0.0.1:{s.getsockname()[1]}"


def _console_lines(page: Path) -> list[tuple[str, list[str]]]:
    """Each ``cmd> LINE`` of the page's text blocks with the lines shown under it."""
    found: list[tuple[str, list[str]]] = []
    for b in BLOCKS:
        if b.file != page or b.language != "text":
            continue
        current: list[str] | None = None  # what the block shows under its latest cmd> line
        for line in b.text.splitlines():
            m = re.match(r"cmd>(?: (.*))?$", line)
            if m:
                current = []
                found.append(((m.group(1) or "").strip(), current))
            elif current is not None and line.strip() and not line.startswith(("│", "┌", "└")):
                current.append(line)
    return found


def _check_console_lines(topology: Path) -> int:
    from rich.console import Console
    from rich.text import Text

    from fprimepy.gds.console import ConsoleState
    from fprimepy.gds.dictionary import load_dictionary

    dictionary = load_dictionary(topology)
    checked = 0
    for page in (TUTORIAL, CONSOLE_PAGE):
        for line, shown in _console_lines(page):
            state = ConsoleState(dictionary)
            outcome = state.execute(line)
            status = state.status.plain if isinstance(state.status, Text) else None
            where = f"{page.relative_to(ROOT)}: cmd> {line}"
            refused = any("^ " in s for s in shown)
            if outcome is False:
                assert status is not None, where
                message = status.splitlines()[-1].split("^ ", 1)[-1].strip()
                assert any(message in s for s in shown), f"{where}: refused: {status}"
            else:
                assert not refused, f"{where}: the page shows it refused; the console accepts it"
                if line.startswith("help ") and state.page is None and shown:
                    assert status is not None and status.splitlines() == shown, where
                if state.page is not None and shown:  # a listing: its lines, at a wide width
                    console = Console(width=200, color_system=None)
                    with console.capture() as capture:
                        console.print(state.page.body)
                    page_lines = [row.rstrip() for row in capture.get().splitlines()]
                    assert [s for s in shown if s not in page_lines] == [], where
            checked += 1
    return checked


@pytest.mark.slow
def test_the_tutorial_runs_as_written(tmp_path: Path) -> None:
    files = _tutorial_files(tmp_path)
    assert {"map.yaml", "patrol.yaml", "scenario.yaml"} <= set(files)
    address = _free_address()
    commands = [
        [w.replace(SERVED, address) for w in words]
        for b in BLOCKS
        if b.file == TUTORIAL and b.language == "sh"
        for words in _commands(b.text)
        if words[0] == "fprimepy"
    ]
    verbs = [words[1] for words in commands]
    for wanted in ("map", "spec", "synth", "demo", "generate", "run", "gds", "cmd"):
        assert wanted in verbs, f"the tutorial has no `fprimepy {wanted}`"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cli = [sys.executable, "-m", "fprimepy.cli"]
    outputs: dict[str, str] = {}
    server: subprocess.Popen[str] | None = None
    log = (tmp_path / "server.log").open("w")
    try:
        for words in commands:
            shown = shlex.join(words)
            if words[1] == "gds":
                continue  # interactive: its lines are checked below
            if "--serve" in words:
                server = subprocess.Popen(
                    [*cli, *words[1:]], cwd=tmp_path, env=env, stdout=log, stderr=log, text=True
                )
                deadline = time.monotonic() + 60
                while "serving on" not in (tmp_path / "server.log").read_text():
                    assert server.poll() is None, (tmp_path / "server.log").read_text()
                    assert time.monotonic() < deadline, "the served deployment never listened"
                    time.sleep(0.2)
                continue
            done = subprocess.run(
                [*cli, *words[1:]],
                cwd=tmp_path,
                env=env,
                capture_output=True,
                text=True,
                timeout=300,
            )
            assert done.returncode == 0, f"`{shown}` exit {done.returncode}:\n{done.stderr}"
            outputs[" ".join(words[1:3])] = done.stdout
    finally:
        if server is not None:
            server.terminate()
            server.wait(timeout=30)
        log.close()
    assert "patrol: realizable" in outputs["synth patrol.yaml"]
    assert "envManager.ENV_SET: Environment: intruder = True" in outputs["demo patrol.yaml"]
    assert "deployment Mission stopped cleanly" in outputs["run dep/distributed.yaml"]
    assert "envManager.SET_ENV: OK" in outputs["cmd --connect"]
    assert _check_console_lines(tmp_path / "dep" / "distributed.yaml") >= 15


def _anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


@pytest.mark.parametrize("doc", DOCUMENTS, ids=lambda d: str(d.relative_to(ROOT)))
def test_links_between_the_documents_resolve(doc: Path) -> None:
    text = doc.read_text(encoding="utf-8")
    prose = re.sub(r"`[^`\n]*`", "", _FENCE.sub("", text))  # no code blocks, no code spans
    for target in re.findall(r"\]\(([^)\s]+)\)", prose):
        if re.match(r"[a-z]+:", target):
            continue  # an outside address
        path, _, anchor = target.partition("#")
        page = (doc.parent / path).resolve() if path else doc
        assert page.is_file(), f"{doc.relative_to(ROOT)}: no such page {target}"
        if anchor and page.suffix == ".md":
            headings = re.findall(r"^#+ (.*)$", _FENCE.sub("", page.read_text("utf-8")), re.M)
            anchors = {_anchor(h) for h in headings}
            assert anchor in anchors, f"{doc.relative_to(ROOT)}: no heading for {target}"
