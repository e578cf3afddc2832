"""`fprimepy fpp project`: the files of an F Prime project, without building them."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.fpp.project import MARKER, fprime_project, merge_sections, write_project
from fprimepy.topology import load_topology
from tests.cpp.conftest import REF, find_framework


@pytest.fixture(scope="module")
def framework(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The real framework if there is one, else a stand-in with only what generation reads."""
    real = find_framework()
    if real is not None:
        return real
    fake = tmp_path_factory.mktemp("fprime")
    (fake / "cmake").mkdir()
    (fake / "cmake" / "FPrime.cmake").write_text("# stand-in\n")
    return fake


def _text(folder: Path, path: str) -> str:
    return (folder / path).read_text(encoding="utf-8")


def test_services_become_fprime_components_at_the_topologys_names_and_ids(
    framework: Path, tmp_path: Path
) -> None:
    project = fprime_project(load_topology(REF), framework, tmp_path)
    write_project(project, tmp_path)
    # the framework's own Ref deployment makes ours RefDeployment
    deployment = "RefDeployment" if (framework / "Ref").is_dir() else "Ref"
    instances = _text(tmp_path, f"{deployment}/Top/instances.fpp")
    for name, kind, base in [
        ("cmdDisp", "Svc.CommandDispatcher", "0x0100"),
        ("eventLogger", "Svc.ActiveLogger", "0x0200"),
        ("tlmStore", "Svc.TlmChan", "0x0300"),
        ("prmDb", "Svc.PrmDb", "0x0400"),
        ("timeSource", "Svc.PosixTime", "0x0500"),
        ("rateDriver", "Svc.RateGroupDriver", "0x0600"),
        ("rateGroup1", "Svc.ActiveRateGroup", "0x0700"),
        ("counter", "fprimepy.components.demo.Counter", "0x1200"),
        ("comm", "Drv.TcpClient", None),
        ("downlink", "Svc.Framer", None),
        ("uplink", "Svc.Deframer", None),
    ]:
        match = re.search(
            rf"instance {name}: {re.escape(kind)} base id (0x[0-9A-Fa-f]+)", instances
        )
        assert match, (name, kind)
        if base is not None:
            assert match.group(1) == base
    topology = _text(tmp_path, f"{deployment}/Top/topology.fpp")
    assert "command connections instance cmdDisp" in topology
    assert "rateDriver.CycleOut[1] -> rateGroup2.CycleIn[0]" in topology
    assert "uplink.comOut -> cmdDisp.seqCmdBuff[0]" in topology


def test_user_components_get_a_skeleton_with_every_handler_answering_commands(
    framework: Path, tmp_path: Path
) -> None:
    project = fprime_project(load_topology(REF), framework, tmp_path)
    assert set(project.skeletons) == {
        "fprimepy/components/demo/SignalGen",
        "fprimepy/components/demo/Recorder",
        "fprimepy/components/demo/Counter",
    }
    write_project(project, tmp_path)
    hpp = _text(tmp_path, "fprimepy/components/demo/SignalGen/SignalGen.hpp")
    assert "void schedIn_handler(FwIndexType portNum, U32 context) override;" in hpp
    assert (
        "void SignalGen_Settings_cmdHandler(FwOpcodeType opCode, U32 cmdSeq, F32 frequency, "
        "F32 amplitude, fprimepy::components::demo::SignalType type) override;" in hpp
    )
    cpp = _text(tmp_path, "fprimepy/components/demo/SignalGen/SignalGen.cpp")
    assert cpp.count("Fw::CmdResponse::OK") == 2
    fpp = _text(tmp_path, "fprimepy/components/demo/Counter/Counter.fpp")
    assert "guarded command Counter_Set(value: U32) opcode 0x2" in fpp
    assert " every {" not in fpp  # FPP 2.2 (F Prime v3.5) has no throttle intervals


def test_regeneration_keeps_skeletons_and_user_sections(framework: Path, tmp_path: Path) -> None:
    project = fprime_project(load_topology(REF), framework, tmp_path)
    write_project(project, tmp_path)
    skeleton = tmp_path / "fprimepy/components/demo/Counter/Counter.cpp"
    skeleton.write_text("// mine\n", encoding="utf-8")
    _written, kept = write_project(project, tmp_path)
    assert kept == 6 and skeleton.read_text(encoding="utf-8") == "// mine\n"
    assert (tmp_path / MARKER).is_file()

    new = "a\n// <<< user: perform\ngenerated\n// >>> user: perform\nb\n"
    old = "x\n// <<< user: perform\nmine\n// >>> user: perform\ny\n"
    assert merge_sections(new, old) == "a\n// <<< user: perform\nmine\n// >>> user: perform\nb\n"


def test_a_folder_that_is_not_a_project_is_refused(framework: Path, tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("keep me\n")
    project = fprime_project(load_topology(REF), framework, tmp_path)
    with pytest.raises(InputError, match="not an fprimepy F Prime project"):
        write_project(project, tmp_path)


def test_mission_components_are_generated_in_cpp_with_the_strategy_table(
    framework: Path, tmp_path: Path, rescap_deployment: Path
) -> None:
    project = fprime_project(
        load_topology(rescap_deployment / "topology.yaml"), framework, tmp_path
    )
    assert not project.skeletons
    assert "rescap/mission/ResCapExecutor" in project.generated
    write_project(project, tmp_path)
    cpp = _text(tmp_path, "rescap/mission/ResCapExecutor/ResCapExecutor.cpp")
    assert cpp.count("@Sensor: ") == 95  # one row per state of the strategy
    assert "log_ACTIVITY_HI_SHOW_TRANSITION" in cpp
    attack = _text(tmp_path, "rescap/actions/attack/Attack/Attack.cpp")
    assert "// <<< user: perform" in attack
    setup = _text(tmp_path, "Mission/Top/MissionTopology.cpp")
    assert 'resCap_attack.configure("ResCap", "attack", 1000u);' in setup
    assert "simManager.configure(1000);" in setup


def test_bad_input_is_one_line_and_exit_2(tmp_path: Path) -> None:
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "fprimepy.cli",
            "fpp",
            "project",
            str(REF),
            "-o",
            str(tmp_path / "p"),
            "--fprime-root",
            str(tmp_path / "nowhere"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1
    assert "not an F Prime framework" in run.stderr


def test_a_mission_on_a_symbolic_strategy_is_refused_in_one_line_and_nothing_is_written(
    framework: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fprimepy.cli import main

    spec = Path(__file__).resolve().parents[2] / "specs" / "rescap" / "rescap.yaml"
    dep = tmp_path / "dep"
    assert main(["generate", str(spec), "-d", str(dep), "--strategy", "symbolic"]) == 0
    capsys.readouterr()
    out = tmp_path / "p"
    args = ["fpp", "project", str(dep / "topology.yaml"), "-o", str(out)]
    assert main([*args, "--fprime-root", str(framework)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert "a symbolic strategy (119 states on BDDs) has no C++ version" in line
    assert line.endswith("generate with --strategy explicit")
    assert not out.exists()
