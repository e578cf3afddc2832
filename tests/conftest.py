"""Fixtures of every test folder: the shared corpus (see :mod:`tests.shared`)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.shared import need


@pytest.fixture
def corpus() -> Path:
    """``corpus/`` of the shared folder; skips (in CI: fails) when it is absent, saying so."""
    return need("corpus") / "corpus"


#: test folders whose session fixtures are costly (an F Prime build, generated missions): with
#: pytest-xdist (``-n 2 --dist loadgroup``, as ``make test`` runs) each stays on one worker, so
#: that its fixtures are made once
_GROUPS = {"cpp": "fprime-cpp", "missions": "missions"}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        parts = item.path.relative_to(Path(__file__).parent).parts
        group = _GROUPS.get(parts[0]) if len(parts) > 1 else None
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
