"""Domain type aliases of the logic layer, in one place (as ``dd/_abc.py`` does)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeAlias

__all__ = ("StateId", "Valuation", "VarName")

VarName: TypeAlias = str
"""A Boolean proposition of the game (a sensor, an action, a custom, or a region bit)."""

Valuation: TypeAlias = Mapping[VarName, bool]
"""An assignment of truth values to variables."""

StateId: TypeAlias = int
"""The number of a state in an explicit strategy automaton."""
