"""Fixtures of the synthesis tests."""

from __future__ import annotations

import pytest

from tests.synth.synth_helpers import Checker, check_automaton


@pytest.fixture
def check_strategy() -> Checker:
    return check_automaton
