"""Generated missions, made once per test session by the real generator (real synthesis).

The subjects of the conformance tests are the deployments a user gets from ``fprimepy generate``:
the four missions of ``specs/`` (ResCap, the ResCap/ResCar team, the alarm team, the landmine team),
ResCap again on a symbolic strategy, and two LTLMoP corpus projects (``firefighting``, ``grocery``) with scenarios of the tests' own.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from fprimepy.cli import main
from tests.shared import shared_folder

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
DATA = Path(__file__).resolve().parent / "data"


@dataclass(frozen=True)
class Mission:
    """One mission as the tests use it: where its specification is and which scenario it plays."""

    name: str
    spec: Path
    scenario: Path
    title: str | None = None
    #: ``fprimepy generate --strategy``: the kind of strategy the mission runs
    strategy: str = "auto"

    @property
    def is_team(self) -> bool:
        return self.spec.name == "team.yaml"


def missions() -> list[Mission]:
    found = [
        Mission(
            "rescap", SPECS / "rescap" / "rescap.yaml", SPECS / "rescap" / "scenario.yaml", "ResCap"
        ),
        # the same mission on a symbolic strategy (BDDs stepped by the executor, not enumerated)
        Mission(
            "rescap-symbolic",
            SPECS / "rescap" / "rescap.yaml",
            SPECS / "rescap" / "scenario.yaml",
            "ResCap",
            strategy="symbolic",
        ),
        Mission(
            "rescap-rescar",
            SPECS / "rescap-rescar" / "team.yaml",
            SPECS / "rescap-rescar" / "scenario.yaml",
        ),
        Mission("alarm", SPECS / "alarm" / "team.yaml", SPECS / "alarm" / "scenario.yaml"),
        Mission("landmine", SPECS / "landmine" / "team.yaml", SPECS / "landmine" / "scenario.yaml"),
    ]
    corpus = shared_folder()
    for name in ("firefighting", "grocery"):
        spec = (corpus or Path("<no shared folder>")) / "corpus" / "ltlmop" / name / f"{name}.spec"
        found.append(Mission(name, spec, DATA / f"{name}-scenario.yaml"))
    return found


MISSIONS = {m.name: m for m in missions()}


def need_spec(mission: Mission) -> None:
    """Skip (or, in CI, fail) when a corpus mission's specification is not here."""
    if mission.spec.exists():
        return
    message = f"{mission.spec} is absent: the LTLMoP corpus lives in ../shared beside the checkout"
    if os.environ.get("CI") == "true":
        pytest.fail(message)
    pytest.skip(message)


@pytest.fixture(scope="session")
def generated(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], Path]:
    """``generated(name)``: the deployment folder of a mission, generated on first use with
    ``--nodes`` (``distributed.yaml``: the built-in simulator, the scenario played by the ground)."""
    made: dict[str, Path] = {}

    def get(name: str) -> Path:
        if name not in made:
            mission = MISSIONS[name]
            need_spec(mission)
            folder = tmp_path_factory.mktemp(name) / "dep"
            args = ["generate", str(mission.spec), "-d", str(folder), "--autostart", "1"]
            args += ["--nodes", "--scenario", str(mission.scenario)]
            args += ["--strategy", mission.strategy]
            if mission.title:
                args += ["--title", mission.title]
            assert main(args) == 0, f"fprimepy generate {mission.spec} failed"
            made[name] = folder
        return made[name]

    return get


@pytest.fixture(scope="session")
def rescap_deployment(generated: Callable[[str], Path]) -> Path:
    """``fprimepy generate specs/rescap/rescap.yaml -d dep --title ResCap --autostart 1``."""
    return generated("rescap")
