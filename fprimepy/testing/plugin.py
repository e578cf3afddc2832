"""pytest fixtures of fprimepy (loaded automatically through the ``pytest11`` entry point).

* ``make_harness(cls, **kwargs)``: a :class:`~fprimepy.testing.ComponentHarness` factory.
* ``virtual_clock``: a fresh :class:`~fprimepy.core.clock.VirtualClock`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest

from fprimepy.core.clock import VirtualClock
from fprimepy.testing.harness import ComponentHarness

__all__ = ("make_harness", "virtual_clock")


@pytest.fixture
def make_harness() -> Callable[..., ComponentHarness[Any]]:
    def make(cls: type[Any], **kwargs: Any) -> ComponentHarness[Any]:
        return ComponentHarness(cls, **kwargs)

    return make


@pytest.fixture
def virtual_clock() -> VirtualClock:
    return VirtualClock()
