"""The built-in simulator in ``fprimepy run``: a team generated with ``--nodes`` has simulated robots
(``--real-world`` keeps the generated components), each node gets the world of its own robots, and
the node that runs ``envManager`` plays the scenario."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

from fprimepy.cli import main
from fprimepy.formats.manifest import Manifest
from fprimepy.sim.live import live_simulation
from fprimepy.topology import load_topology

ROOT = Path(__file__).resolve().parents[2]
TEAM = ROOT / "specs" / "rescap-rescar" / "team.yaml"


@pytest.fixture(scope="module")
def team(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``fprimepy generate TEAM -d DIR --nodes --autostart 1``: the simulated default."""
    folder = tmp_path_factory.mktemp("live") / "team"
    argv = ["generate", str(TEAM), "-d", str(folder), "--nodes", "--autostart", "1", "--no-verify"]
    assert main(argv) == 0
    return folder


def instances(folder: Path) -> dict[str, dict[str, object]]:
    data = yaml.safe_load((folder / "distributed.yaml").read_text(encoding="utf-8"))
    found: dict[str, dict[str, object]] = data["instances"]
    return found


def test_nodes_get_the_simulators_robots_and_the_scenario_beside_the_team(team: Path) -> None:
    split = instances(team)
    assert split["resCarStart"]["class"] == "fprimepy.components.sim.SimStart"
    assert split["resCarMove"]["class"] == "fprimepy.components.sim.SimMove"
    assert split["resCar_any_region"]["class"] == "fprimepy.components.sim.SimUninterruptibleAction"
    assert split["resCap_take_photo"]["class"] == "fprimepy.components.sim.SimSyncAction"
    assert split["resCarSim"] == {
        "class": "fprimepy.components.sim.SimRobot",
        "base_id": 0x11800,
        "init": {"mission": "ResCar"},
        "node": "rescar",
    }
    assert split["resCapSim"]["node"] == "rescap"
    assert split["envManager"]["node"] == "ground"
    scenario = (TEAM.parent / "scenario.yaml").read_text(encoding="utf-8")
    assert (team / "scenario.yaml").read_text(encoding="utf-8") == scenario
    manifest = Manifest.read(team)
    assert manifest is not None and "scenario.yaml" in manifest.shared  # clean removes it
    # the single-process topology keeps the generated components
    plain = yaml.safe_load((team / "topology.yaml").read_text(encoding="utf-8"))["instances"]
    assert plain["resCar_any_region"]["class"] == "rescar.actions.any_region.AnyRegion"


def test_real_world_keeps_the_generated_components_and_drops_the_scenario(
    team: Path, tmp_path: Path
) -> None:
    folder = tmp_path / "team"
    shutil.copytree(team, folder)
    argv = ["generate", str(TEAM), "-d", str(folder), "--nodes", "--real-world", "--no-verify"]
    assert main(argv) == 0
    split = instances(folder)
    assert split["resCarStart"]["class"] == "fprimepy.components.mission.StartAction"
    assert split["resCar_any_region"]["class"] == "rescar.actions.any_region.AnyRegion"
    assert "resCarSim" not in split
    assert not (folder / "scenario.yaml").exists()  # the earlier copy would play here
    topology = load_topology(folder / "distributed.yaml")
    assert live_simulation(topology, instances=["resCarExecutor", "resCarStart"]) is None


def test_real_world_and_scenario_go_with_nodes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["generate", str(TEAM), "-d", str(tmp_path / "x"), "--real-world"]) == 2
    assert "--real-world goes with --nodes" in capsys.readouterr().err


def test_each_node_simulates_its_own_robots_and_the_ground_plays_the_scenario(
    team: Path,
) -> None:
    topology = load_topology(team / "distributed.yaml")
    where = {n: s.node for n, s in topology.spec.instances.items()}
    rescar = live_simulation(topology, instances=[n for n, at in where.items() if at == "rescar"])
    assert rescar is not None and rescar.world is not None and not rescar.plays
    assert list(rescar.world.vehicles) == ["ResCar"]
    assert rescar.world.vehicles["ResCar"].kind == "ground"  # as the scenario says
    assert sorted(rescar.overrides) == [
        "resCarMove",
        "resCarSim",
        "resCarStart",
        "resCar_any_region",
    ]
    assert rescar.overrides["resCar_any_region"]["behaviour"] == {"do": "fetch", "work_time": 3}
    assert rescar.overrides["resCarMove"]["stay_time"] == 5
    ground = live_simulation(topology, instances=[n for n, at in where.items() if at == "ground"])
    assert ground is not None and ground.world is None and ground.plays
    assert [s.at for s in ground.scenario.timeline] == [40]
    silent = [n for n, at in where.items() if at == "ground"]
    assert live_simulation(topology, instances=silent, timeline=False) is None


def test_the_whole_team_in_one_process_plays_the_demo_story_and_ends(
    team: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``fprimepy run team/distributed.yaml --virtual-time``: the demo's story, without nodes."""
    assert main(["run", str(team / "distributed.yaml"), "--virtual-time"]) == 0
    lines = capsys.readouterr().out.splitlines()

    def first(text: str, after: int = -1) -> int:
        return next(i for i, line in enumerate(lines) if text in line and i > after)

    casualty = first("[ResCap] Environment Sensor Updates: ground_casualty = 1")
    arrived = first("[ResCar] any_region: arrived at p", casualty)
    back = first("[ResCar] any_region: back at p1.", arrived)
    released = first("[ResCap] Environment Sensor Updates: ground_casualty = 0", back)
    first("resCapMove.MOVEFINISHED: [ResCap] Arrived at", released)  # patrols again
    first("[ResCap] Simulation Stopped --", released)  # the scenario's end pauses the robots
    assert any("scenario: ended (100 s after the deployment started)" in line for line in lines)
    assert not any("template action" in line for line in lines)  # simulated, not the templates
