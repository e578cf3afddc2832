"""Fixtures of every test folder: the shared corpus (see :mod:`tests.shared`)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.shared import need


@pytest.fixture
def corpus() -> Path:
    """``corpus/`` of the shared folder; skips (in CI: fails) when it is absent, saying so."""
    return need("corpus") / "corpus"
