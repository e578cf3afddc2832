"""A user's component, written as the README shows, passes ``mypy --strict`` with the fprimepy
plugin, ``String[40]`` included, both as an annotation and as a value; and a type error in it is
still found (so the check is not vacuous)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

#: mypy analyses fprimepy and its dependencies once, with an empty cache: some 5 s
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]

COMPONENT = """\
from fprimepy import (
    F32,
    U32,
    ActiveComponent,
    PassiveComponent,
    Port,
    Severity,
    String,
    async_input,
    command,
    event,
    output,
    parameter,
    sync_input,
    telemetry,
)


class Value(Port):
    value: F32


class Label(Port):
    text: String[40]


class Gain(ActiveComponent):
    out = output(Value)
    GAIN = parameter(F32, default=2.0)  # adds GAIN_PRM_SET / GAIN_PRM_SAVE
    Last = telemetry(F32, update="on_change")
    Name = telemetry(String[40], update="on_change")

    @async_input(Value, priority=5, queue_full="drop")
    def inp(self, index: int, value: float) -> None:
        self.Last.write(value * self.GAIN.value)
        self.out(value * self.GAIN.value)

    @command(kind="async")
    def RESET(self) -> None:
        self.Reset()

    @command()
    def RENAME(self, name: String[40]) -> None:
        self.Name.write(name)
        self.Renamed(name, len(name))

    @event(Severity.ACTIVITY_HI, "Gain reset")
    def Reset(self) -> None: ...

    @event(Severity.ACTIVITY_LO, "Renamed to {} ({} characters)")
    def Renamed(self, name: String[40], length: U32) -> None: ...


class Labeller(PassiveComponent):
    labelOut = output(Label)
    Labelled = telemetry(U32)

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.count = 0

    @sync_input(Value)
    def valueIn(self, index: int, value: float) -> None:
        self.count += 1
        self.Labelled.write(self.count)
        self.labelOut(f"{value:.1f}")
"""

# The package is installed editable, through an import hook mypy does not run; so mypy finds it
# on mypy_path, and reports its errors no more than those of any installed package.
CONFIG = f"""\
[mypy]
plugins = fprimepy.mypy_plugin
mypy_path = {ROOT}

[mypy-fprimepy.*]
follow_imports = silent
"""


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One mypy cache for the module's runs: fprimepy and its dependencies are analysed once."""
    return tmp_path_factory.mktemp("mypy_cache")


def mypy(tmp_path: Path, cache: Path, source: str) -> subprocess.CompletedProcess[str]:
    """``python -m mypy --strict`` on ``source`` as the user's file ``gain.py``."""
    (tmp_path / "gain.py").write_text(source, encoding="utf-8")
    config = tmp_path / "mypy.ini"
    config.write_text(CONFIG, encoding="utf-8")
    return subprocess.run(
        [
            *(sys.executable, "-m", "mypy", "--strict", "--config-file", str(config)),
            *("--cache-dir", str(cache), "gain.py"),
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def test_a_component_as_the_readme_writes_it_passes_mypy_strict(
    tmp_path: Path, cache: Path
) -> None:
    result = mypy(tmp_path, cache, COMPONENT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found in 1 source file" in result.stdout


@pytest.mark.parametrize(
    ("old", "new", "error"),
    [
        (
            "self.Renamed(name, len(name))",
            "self.Renamed(len(name), len(name))",
            'Argument 1 to "Renamed" of "Gain" has incompatible type "int"; expected "str"',
        ),
        (
            "def RENAME(self, name: String[40])",
            "def RENAME(self, name: String[0])",
            "String takes one positive size, as in String[40]",
        ),
        (
            "Name = telemetry(String[40]",
            'Name = telemetry(String["x"]',
            'Invalid index type "str" for "type[String]"; expected type "int"',
        ),
    ],
    ids=["int-for-a-string-argument", "annotation-without-a-size", "value-without-a-size"],
)
def test_a_type_error_in_the_component_fails_mypy(
    tmp_path: Path, cache: Path, old: str, new: str, error: str
) -> None:
    assert COMPONENT.count(old) == 1
    result = mypy(tmp_path, cache, COMPONENT.replace(old, new))
    assert result.returncode == 1, result.stdout + result.stderr
    assert error in result.stdout
