"""``fprimepy new``: what it writes runs as it says.

A new component's own test passes under pytest, and the module passes ``mypy --strict`` (with the
plugin) and ``ruff``; a new deployment passes ``fprimepy check`` and ``fprimepy run``; a new
mission is realizable and its demo runs to the end. Bad names and existing files are refused with
one line and exit 2, and nothing is written then.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.errors import InputError
from fprimepy.scaffold import component_files, new_component, snake_case
from tests.shared import ROOT

CLI = (sys.executable, "-m", "fprimepy.cli")


def _run(*words: str | Path, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTEST_ADDOPTS"}
    return subprocess.run(
        [str(w) for w in words],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
        env=env,
    )


def _pytest(folder: Path, ini: Path) -> subprocess.CompletedProcess[str]:
    """pytest on ``folder`` alone, with an empty configuration (not the repository's)."""
    ini.write_text("", encoding="utf-8")
    return _run(
        *(sys.executable, "-m", "pytest", folder, "-q", "-p", "no:cacheprovider"),
        *("-c", ini, "--rootdir", folder),
        cwd=folder,
    )


# ------------------------------------------------------------------------------ fast: in process


@pytest.mark.parametrize(
    ("name", "module"),
    [
        ("Blinker", "blinker"),
        ("SignalGen", "signal_gen"),
        ("HTTPServer", "http_server"),
        ("Blinker2", "blinker2"),
        ("ABC", "abc"),
    ],
)
def test_snake_case(name: str, module: str) -> None:
    assert snake_case(name) == module


def test_new_component_prints_what_it_wrote_and_what_to_run_next(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "mypkg"
    assert main(["new", "component", "SignalGen", "--kind", "passive", "-o", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["signal_gen.py", "test_signal_gen.py"]
    lines = capsys.readouterr().out.splitlines()
    assert lines == [
        f"wrote {out / 'signal_gen.py'}",
        f"wrote {out / 'test_signal_gen.py'}",
        "next:",
        f"  pytest {out / 'test_signal_gen.py'}",
    ]
    module = (out / "signal_gen.py").read_text()
    assert "class SignalGen(PassiveComponent):" in module
    assert "@sync_input(Sched)" in module and "def SignalGen_Set(self, value: U32)" in module
    assert "from signal_gen import SignalGen" in (out / "test_signal_gen.py").read_text()


def test_the_test_imports_the_component_from_its_package(tmp_path: Path) -> None:
    (tmp_path / "robot" / "parts").mkdir(parents=True)
    (tmp_path / "robot" / "__init__.py").write_text("")
    (tmp_path / "robot" / "parts" / "__init__.py").write_text("")
    files = component_files("Lamp", "queued", tmp_path / "robot" / "parts")
    test = files[tmp_path / "robot" / "parts" / "test_lamp.py"]
    assert "from robot.parts.lamp import Lamp" in test


@pytest.mark.parametrize(
    ("name", "says"),
    [
        ("blinker", "is not a CamelCase Python identifier"),
        ("Blink-er", "is not a CamelCase Python identifier"),
        ("2Fast", "is not a CamelCase Python identifier"),
        ("None", "is not a CamelCase Python identifier"),
        ("Sched", "a name the component's module already uses"),
        ("TestLamp", "pytest would collect the class as a test"),
        ("Random", "would hide the package 'random'"),
    ],
)
def test_a_bad_name_is_one_line_and_exit_two_and_nothing_is_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, says: str
) -> None:
    out = tmp_path / "out"
    assert main(["new", "component", name, "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and captured.err.startswith("error: component name")
    assert says in captured.err
    assert not out.exists()


def test_a_bad_kind_is_exit_two(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["new", "component", "Blinker", "--kind", "busy", "-o", str(tmp_path)])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice" in err and "busy" in err
    with pytest.raises(InputError, match="component kind 'busy' is not one of active"):
        new_component("Blinker", "busy", tmp_path)


def test_a_bad_mission_name_is_exit_two(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["new", "mission", str(tmp_path / "m"), "--name", "Patrol"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "mission name 'Patrol' is not a lower-case" in err
    assert not (tmp_path / "m").exists()


@pytest.mark.parametrize(
    ("words", "existing", "untouched"),
    [
        (["component", "Blinker", "-o", "{dir}"], "test_blinker.py", "blinker.py"),
        (["deployment", "{dir}"], "app/blinker.py", "topology.yaml"),
        (["mission", "{dir}"], "map.yaml", "patrol.yaml"),
    ],
    ids=["component", "deployment", "mission"],
)
def test_an_existing_file_is_never_overwritten_and_nothing_is_written(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    words: list[str],
    existing: str,
    untouched: str,
) -> None:
    mine = tmp_path / existing
    mine.parent.mkdir(parents=True, exist_ok=True)
    mine.write_text("# mine\n")
    before = sorted(tmp_path.rglob("*"))
    assert main(["new", *(w.format(dir=tmp_path) for w in words)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == f"error: {mine} exists already; not overwriting it (nothing written)\n"
    assert mine.read_text() == "# mine\n"
    assert not (tmp_path / untouched).exists()
    assert sorted(tmp_path.rglob("*")) == before


# ------------------------------------------------------------------------- slow: subprocesses


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["active", "queued", "passive"])
def test_a_new_components_own_test_passes_under_pytest(tmp_path: Path, kind: str) -> None:
    out = tmp_path / "out"
    made = _run(*CLI, "new", "component", "Blinker", "--kind", kind, "-o", out, cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    assert f"pytest {out / 'test_blinker.py'}" in made.stdout
    tested = _pytest(out, tmp_path / "pytest.ini")
    assert tested.returncode == 0, tested.stdout + tested.stderr
    assert "3 passed" in tested.stdout


def _ruff_rules() -> tuple[str, str]:
    """The repository's ruff rules (``--select``, ``--ignore``), long lines checked at 88 too."""
    lint = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["ruff"]["lint"]
    ignore = [rule for rule in lint.get("ignore", []) if rule != "E501"]
    return ",".join(lint["select"]), ",".join(ignore)


@pytest.mark.slow
def test_new_components_and_deployments_pass_mypy_strict_and_ruff(tmp_path: Path) -> None:
    comps, dep = tmp_path / "comps", tmp_path / "dep"
    for name, kind in (("Blinker", "active"), ("PumpControl", "queued"), ("Lamp", "passive")):
        assert main(["new", "component", name, "--kind", kind, "-o", str(comps)]) == 0
    assert main(["new", "deployment", str(dep)]) == 0
    # the package is installed editable, through an import hook mypy does not run (as in
    # tests/test_typecheck.py): mypy finds it on mypy_path and reports none of its errors
    config = tmp_path / "mypy.ini"
    config.write_text(
        f"[mypy]\nplugins = fprimepy.mypy_plugin\nmypy_path = {ROOT}\n\n"
        "[mypy-fprimepy.*]\nfollow_imports = silent\n",
        encoding="utf-8",
    )
    typed = _run(
        *(sys.executable, "-m", "mypy", "--strict", "--config-file", config),
        *("--cache-dir", tmp_path / "mypy_cache", "comps", "dep"),
        cwd=tmp_path,
    )
    assert typed.returncode == 0, typed.stdout + typed.stderr
    assert "Success: no issues found in 9 source files" in typed.stdout
    select, ignore = _ruff_rules()
    ruff = (sys.executable, "-m", "ruff")
    linted = _run(
        *ruff,
        "check",
        "--isolated",
        "--select",
        select,
        "--ignore",
        ignore,
        comps,
        dep,
        cwd=tmp_path,
    )
    assert linted.returncode == 0, linted.stdout + linted.stderr
    formatted = _run(*ruff, "format", "--isolated", "--check", comps, dep, cwd=tmp_path)
    assert formatted.returncode == 0, formatted.stdout + formatted.stderr


@pytest.mark.slow
def test_a_new_deployment_checks_runs_and_its_component_test_passes(tmp_path: Path) -> None:
    dep = tmp_path / "my-robot"
    made = _run(*CLI, "new", "deployment", dep, cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    topology = dep / "topology.yaml"
    assert f"fprimepy run {topology} --duration 3" in made.stdout
    elsewhere = tmp_path / "elsewhere"  # the topology's own package is found from any folder
    elsewhere.mkdir()
    checked = _run(*CLI, "check", topology, cwd=elsewhere)
    assert checked.returncode == 0, checked.stderr
    assert "8 instances" in checked.stdout and "topology MyRobot" in checked.stdout
    ran = _run(*CLI, "run", topology, "--duration", "3", cwd=elsewhere)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    assert "Opcode 1000 registered" in ran.stdout  # blinker's first command
    assert "deployment MyRobot stopped cleanly" in ran.stdout
    assert "HandlerFault" not in ran.stdout
    tested = _pytest(dep, tmp_path / "pytest.ini")
    assert tested.returncode == 0, tested.stdout + tested.stderr
    assert "3 passed" in tested.stdout


@pytest.mark.slow
def test_a_new_mission_is_realizable_and_its_demo_runs_to_the_end(tmp_path: Path) -> None:
    made = _run(*CLI, "new", "mission", "mission", cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    project = Path("mission") / "patrol.yaml"
    assert f"fprimepy synth {project}" in made.stdout
    checked = _run(*CLI, "spec", "check", project, cwd=tmp_path)
    assert checked.returncode == 0, checked.stderr
    synth = _run(*CLI, "synth", project, cwd=tmp_path)
    assert synth.returncode == 0, synth.stderr
    assert "patrol: realizable" in synth.stdout
    demo = _run(*CLI, "demo", project, "--out", "out", "--no-gif", cwd=tmp_path)
    assert demo.returncode == 0, demo.stdout + demo.stderr
    transitions = [line for line in demo.stdout.splitlines() if "SHOW_TRANSITION" in line]
    assert len(transitions) >= 4, demo.stdout
    assert any("@Region: p2(hall)" in line for line in transitions)
    # the reaction: while the person is there, the robot greets them
    assert "Environment Sensor Updates: person = 1" in demo.stdout
    assert any("person[1]; @Action: greet[1]" in line for line in transitions)
    assert "patrolExecutor.STOP_RECV" in demo.stdout
    assert (tmp_path / "out" / "events.jsonl").is_file()
    assert not (tmp_path / "out" / "run.gif").exists()
