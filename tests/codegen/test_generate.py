"""The generator: ResCap from its specification to a deployment that runs and reacts as the strategy says."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from fprimepy import CmdResponse, EventRecord, VirtualClock
from fprimepy.cli import main
from fprimepy.codegen import MANIFEST, generate
from fprimepy.codegen.generate import clean
from fprimepy.errors import InputError
from fprimepy.formats.manifest import Manifest
from fprimepy.topology import Deployment, load_topology

ROOT = Path(__file__).resolve().parents[2]
RESCAP = ROOT / "specs" / "rescap" / "rescap.yaml"
RESCAR = ROOT / "specs" / "rescar" / "rescar.yaml"


@pytest.fixture(scope="module")
def rescap_deployment(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("deploy") / "dep"
    generate(RESCAP, folder, title="ResCap", autostart=0.5)
    return folder


def run_with(folder: Path) -> Deployment:
    return Deployment(load_topology(folder / "topology.yaml"), clock=VirtualClock(autojump=True))


async def sense(folder: Path, at: float, sensor: str, then: float) -> list[EventRecord]:
    """Run the deployment, set ``sensor`` at ``at`` seconds, run ``then`` more; its events."""
    dep = run_with(folder)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        await dep.clock.sleep(at)
        assert await dep.command("envManager.SET_ENV", [sensor, True]) is CmdResponse.OK
        await dep.clock.sleep(then)
    return seen


def states(seen: list[EventRecord]) -> list[str]:
    return [e.text for e in seen if e.name == "SHOW_TRANSITION"]


def test_generated_deployment_has_the_thesis_instances_and_connections(
    rescap_deployment: Path,
) -> None:
    topology = load_topology(rescap_deployment / "topology.yaml")
    names = set(topology.spec.instances)
    assert {
        "simManager",
        "envManager",
        "resCapController",
        "resCapExecutor",
        "resCapStart",
        "resCapMove",
    } <= names
    assert {"resCap_attack", "resCap_attack_over", "resCap_take_photo"} <= names
    direct = {str(c) for c in topology.connections if c.origin == "direct"}
    assert "envManager.envSetOut[0] -> resCapExecutor.envSetIn[0]" in direct
    assert "resCapController.wakeOut[0] -> resCapExecutor.wakeIn[0]" in direct
    assert "resCapExecutor.callbackOut[0] -> resCapController.callbackIn[0]" in direct
    assert "resCapExecutor.actOut[0] -> resCap_attack.actIn[0]" in direct


async def test_rescap_patrols_and_reacts_to_enemy_with_attack_then_attack_mode(
    rescap_deployment: Path,
) -> None:
    seen = await sense(rescap_deployment, 30.0, "enemy", 20.0)
    names = [e.name for e in seen]
    assert names.index("INIT_SUCC") < names.index("START_RECV") < names.index("STARTFINISHED")
    before = [t for t in states(seen) if "enemy[0]" in t]
    assert len({t.split("@Region: ")[1] for t in before}) >= 3  # it patrolled
    after = [t for t in states(seen) if "enemy[1]" in t]
    assert any("attack[1]" in t for t in after)
    first_attack = next(i for i, t in enumerate(after) if "attack[1]" in t)
    assert any("attack_mode[1]" in t for t in after[first_attack:])
    assert "ENV_UPDATE" in names


async def test_rescap_takes_a_photo_and_stays_while_a_casualty_is_sensed(
    rescap_deployment: Path,
) -> None:
    seen = await sense(rescap_deployment, 25.0, "ground_casualty", 20.0)
    after = [t for t in states(seen) if "ground_casualty[1]" in t]
    assert any("take_photo[1]" in t for t in after)
    regions = {t.split("@Region: ")[1] for t in after}
    assert len(regions) == 1  # it stays where it is


async def test_generated_action_templates_say_in_the_log_that_they_only_wait(
    rescap_deployment: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)  # the deployment is outside: its path is shown whole
    seen = await sense(rescap_deployment, 30.0, "enemy", 5.0)
    done = [e for e in seen if e.name == "TEMPLATE_ACTION"]
    assert done and done[0].instance == "resCap_attack"
    attack = rescap_deployment / "rescap" / "actions" / "attack.py"
    assert done[0].text == (
        f"[ResCap] attack: template action (edit {attack.resolve()}) completed after 1 s"
    )
    assert done[0].severity.name == "WARNING_LO"
    seen = await sense(rescap_deployment, 25.0, "ground_casualty", 1.0)
    photo = [e.text for e in seen if e.name == "TEMPLATE_ACTION"]
    assert photo == [
        "[ResCap] take_photo: template action "
        f"(edit {attack.resolve().with_name('take_photo.py')}) completed after 0 s"
    ]


async def test_a_template_inside_the_current_folder_is_named_relative_to_it(
    rescap_deployment: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(rescap_deployment.parent)
    seen = await sense(rescap_deployment, 30.0, "enemy", 5.0)
    texts = [e.text for e in seen if e.name == "TEMPLATE_ACTION"]
    assert (
        texts[0]
        == "[ResCap] attack: template action (edit dep/rescap/actions/attack.py) completed after 1 s"
    )


def test_append_adds_a_robot_and_leaves_the_first_alone(tmp_path: Path) -> None:
    folder = tmp_path / "dep"
    generate(RESCAP, folder, title="ResCap")
    user_file = folder / "rescap" / "actions" / "attack.py"
    user_file.write_text(user_file.read_text() + "# my change\n")
    before = (folder / "rescap" / "mission.py").read_text()
    result = generate(RESCAR, folder, mode="append", title="ResCar")
    assert result.mission == "rescar"
    assert (folder / "rescap" / "mission.py").read_text() == before
    assert user_file.read_text().endswith("# my change\n")
    topology = load_topology(folder / "topology.yaml")
    assert {"resCapExecutor", "resCarExecutor"} <= set(topology.spec.instances)
    assert "simManager.simControlOut[1] -> resCarController.simControlIn[0]" in {
        str(c) for c in topology.connections
    }


def test_append_refuses_a_mission_name_that_collides(tmp_path: Path) -> None:
    folder = tmp_path / "dep"
    generate(RESCAP, folder)
    with pytest.raises(InputError, match=r"mission 'rescap' is already in"):
        generate(RESCAP, folder, mode="append")


def test_clean_removes_generated_files_and_keeps_user_code(tmp_path: Path) -> None:
    folder = tmp_path / "dep"
    generate(RESCAP, folder)
    (folder / "notes.txt").write_text("mine")
    result = clean(folder)
    assert "topology.yaml" in result.removed and MANIFEST not in result.removed
    left = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert left == [
        MANIFEST,
        "notes.txt",
        "rescap/actions/attack.py",
        "rescap/actions/attack_over.py",
        "rescap/actions/take_photo.py",
    ]
    manifest = Manifest.read(folder)
    assert manifest is not None and manifest.missions == []
    assert manifest.kept_user_code == [
        "rescap/actions/attack.py",
        "rescap/actions/attack_over.py",
        "rescap/actions/take_photo.py",
    ]


def test_generate_after_clean_takes_the_folder_again_and_keeps_user_code(tmp_path: Path) -> None:
    folder = tmp_path / "dep"
    generate(RESCAP, folder)
    user_file = folder / "rescap" / "actions" / "attack.py"
    user_file.write_text(user_file.read_text() + "# my change\n")
    clean(folder)
    result = generate(RESCAP, folder)
    assert "rescap/actions/attack.py" in result.kept
    assert user_file.read_text().endswith("# my change\n")
    load_topology(folder / "topology.yaml")
    manifest = Manifest.read(folder)
    assert manifest is not None and manifest.kept_user_code == []
    assert [m.name for m in manifest.missions] == ["rescap"]


def test_clean_twice_is_harmless(tmp_path: Path) -> None:
    folder = tmp_path / "dep"
    generate(RESCAP, folder)
    clean(folder)
    again = clean(folder)
    assert again.removed == [] and len(again.kept) == 3


def test_generate_refuses_a_folder_that_is_not_a_deployment(tmp_path: Path) -> None:
    (tmp_path / "something.txt").write_text("x")
    with pytest.raises(InputError, match=r"is not a fprimepy deployment"):
        generate(RESCAP, tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["something.txt"]


def test_strategy_newer_than_the_specification_is_reused(tmp_path: Path) -> None:
    folder = tmp_path / "dep"
    first = generate(RESCAP, folder)
    again = generate(RESCAP, folder)
    assert not first.reused_strategy and again.reused_strategy
    assert again.states == first.states


def test_unrealizable_specification_prints_the_diagnosis_and_exits_three(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec_dir = tmp_path / "bad"
    shutil.copytree(RESCAP.parent, spec_dir)
    text = (spec_dir / "rescap.txt").read_text()
    (spec_dir / "rescap.txt").write_text(text + "\nAlways not left.\nVisit left.\n")
    code = main(["generate", str(spec_dir / "rescap.yaml"), "--deployment", str(tmp_path / "dep")])
    assert code == 3
    err = capsys.readouterr().err
    assert "has no strategy; nothing was generated" in err
    assert not (tmp_path / "dep").exists()


TEAM = ROOT / "specs" / "rescap-rescar" / "team.yaml"


async def test_team_links_wake_rescar_with_the_region_and_resume_rescap(tmp_path: Path) -> None:
    from fprimepy.codegen import generate_team

    folder = tmp_path / "team"
    generate_team(TEAM, folder, autostart=0.5)
    dep = run_with(folder)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        await dep.clock.sleep(25.0)
        await dep.command("envManager.SET_ENV", ["ground_casualty", True])
        await dep.clock.sleep(30.0)
    signals = [(e.instance, e.text) for e in seen if e.name == "SIGNAL_SENT"]
    assert signals[0][0] == "resCapExecutor"
    assert signals[0][1].startswith("[ResCap] Signal find_casualty = 1 sent (region p")
    assert ("resCarExecutor", "[ResCar] Signal ground_casualty = 0 sent (region )") in signals
    car = [e.text for e in seen if e.instance == "resCarExecutor" and e.name == "ENV_UPDATE"]
    assert car == [
        ">> [ResCar] Environment Sensor Updates: find_casualty = 1",
        ">> [ResCar] Environment Sensor Updates: find_casualty = 0",
    ]
    last_cap = [t for t in states(seen) if t.startswith("[ResCap]")][-1]
    assert "ground_casualty[0]" in last_cap and "take_photo[0]" in last_cap  # patrolling again


def test_team_link_to_an_unknown_sensor_names_the_line(tmp_path: Path) -> None:
    from fprimepy.codegen import generate_team

    team = tmp_path / "team.yaml"
    team.write_text(
        TEAM.read_text()
        .replace("../rescap/", f"{RESCAP.parent}/")
        .replace("../rescar/", f"{RESCAR.parent}/")
        .replace("ResCar.find_casualty", "ResCar.find_casualties")
    )
    with pytest.raises(
        InputError, match=r"ResCar has no sensor 'find_casualties'; did you mean 'find_casualty'\?"
    ) as info:
        generate_team(team, tmp_path / "dep")
    assert info.value.location is not None and info.value.location.line == 10


_LINE_MAP = """\
units: m
boundary: [[0, 0], [300, 0], [300, 100], [0, 100]]
regions:
  - name: r1
    points: [[0, 0], [100, 0], [100, 100], [0, 100]]
  - name: r2
    points: [[100, 0], [200, 0], [200, 100], [100, 100]]
  - name: r3
    points: [[200, 0], [300, 0], [300, 100], [200, 100]]
"""


async def test_the_log_names_locative_regions_as_the_sentences_say_them(tmp_path: Path) -> None:
    (tmp_path / "map.yaml").write_text(_LINE_MAP, encoding="utf-8")
    (tmp_path / "line.yaml").write_text(
        "name: line\nsensors: []\nactions: []\nmap: map.yaml\nspecification: |\n"
        "  Robot starts in r1\n  Visit between r1 and r3\n  Visit r1\n",
        encoding="utf-8",
    )
    folder = tmp_path / "dep"
    generate(tmp_path / "line.yaml", folder, autostart=0.5)
    config = json.loads((folder / "line" / "config" / "mission.json").read_text(encoding="utf-8"))
    # before, the locative region was left out ("$" in its name): "@Region: p2(r2)"
    assert config["region_names"] == {
        "p1": ["r1"],
        "p2": ["r2", "between r1 and r3"],
        "p3": ["r3"],
    }
    dep = run_with(folder)
    seen: list[EventRecord] = []
    dep.on_event(seen.append)
    async with dep.running():
        await dep.clock.sleep(20.0)
    assert any(t.endswith("@Region: p2(r2,between r1 and r3).") for t in states(seen))
