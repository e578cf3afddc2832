"""Shared inputs: the reference topology and a generated ResCap deployment, loaded once."""

from __future__ import annotations

from pathlib import Path

import pytest

from fprimepy.codegen import generate
from fprimepy.topology import Topology, load_topology

ROOT = Path(__file__).resolve().parents[2]
REF = ROOT / "topologies" / "ref.yaml"
RESCAP_SPEC = ROOT / "specs" / "rescap" / "rescap.yaml"


@pytest.fixture(scope="session")
def ref_topology() -> Topology:
    return load_topology(REF)


@pytest.fixture(scope="session")
def rescap_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("rescap")
    generate(RESCAP_SPEC, folder, title="ResCap")
    return folder


@pytest.fixture(scope="session")
def rescap_topology(rescap_folder: Path) -> Topology:
    return load_topology(rescap_folder / "topology.yaml")
