"""Domain type aliases of the logic layer, in one place (as ``dd/_abc.py`` does)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal, TypeAlias

__all__ = ("Semantics", "StateId", "Valuation", "VarName")

VarName: TypeAlias = str
"""A Boolean proposition of the game (a sensor, an action, a custom, or a region bit)."""

Valuation: TypeAlias = Mapping[VarName, bool]
"""An assignment of truth values to variables."""

StateId: TypeAlias = int
"""The number of a state in an explicit strategy automaton."""

Semantics: TypeAlias = Literal["standard", "robotics"]
"""How a strategy must meet the initial condition: ``standard`` (GR(1)'s, every admissible initial
input) or ``robotics`` (slugs' ``--sysInitRoboticsSemantics``, LTLMoP's: every full valuation)."""
