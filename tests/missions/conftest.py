"""Generated missions, made once per test session by the real generator (real synthesis)."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.cli import main

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"


@pytest.fixture(scope="session")
def rescap_deployment(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``fprimepy generate specs/rescap/rescap.yaml -d dep --title ResCap --autostart 1``."""
    folder = tmp_path_factory.mktemp("rescap") / "dep"
    args = ["generate", str(SPECS / "rescap" / "rescap.yaml"), "-d", str(folder)]
    assert main([*args, "--title", "ResCap", "--autostart", "1"]) == 0
    return folder
