"""Fixtures: a small project on disk (a three-region line map, a project file, a sentence file)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

MAP = """\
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

PROJECT = """\
name: small
sensors: [person, fire]
actions: [pick_up, radio]
customs: [carrying]
map: map.yaml
specification: spec.txt
"""


@pytest.fixture
def make_project(tmp_path: Path) -> Callable[[str], Path]:
    """Write the small project with ``sentences`` as its ``spec.txt``; return the project file."""

    def make(sentences: str, project: str = PROJECT) -> Path:
        (tmp_path / "map.yaml").write_text(MAP)
        (tmp_path / "spec.txt").write_text(sentences)
        path = tmp_path / "small.yaml"
        path.write_text(project)
        return path

    return make
