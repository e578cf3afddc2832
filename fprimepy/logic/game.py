"""The GR(1) game: what the specification front end produces and the synthesizer solves.

A game has environment (input) variables, system (output) variables, and six parts: initial
conditions, safety (``[]``) and liveness (``[]<>``) for each player. Every conjunct remembers where it
came from (:class:`Origin`), so that a diagnosis can name the user's own sentences.

Semantics (Bloem et al., *Synthesis of Reactive(1) Designs*, JCSS 2012): the environment moves first;
the system picks its next values after seeing the environment's next values. The specification is
``(env_init & []env_safety & /\\ []<>env_liveness) -> (sys_init & []sys_safety & /\\ []<>sys_liveness)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

from fprimepy.logic.formula import Formula, conj
from fprimepy.logic.types import Valuation, VarName

__all__ = ("Conjunct", "GR1Game", "Origin", "Part", "RegionEncoding")

Part = Literal["env_init", "sys_init", "env_safety", "sys_safety", "env_liveness", "sys_liveness"]
PARTS: tuple[Part, ...] = (
    "env_init",
    "sys_init",
    "env_safety",
    "sys_safety",
    "env_liveness",
    "sys_liveness",
)


@dataclass(frozen=True)
class Origin:
    """Where a conjunct came from.

    ``kind`` is ``"sentence"`` for the user's own text (then ``file``/``line``/``text`` name it), or
    a generated constraint: ``"topology"`` (region adjacency), ``"region"`` (mutual exclusion / valid
    region encoding), ``"memory"``, ``"input"`` (a conjunct read from a ``.slugsin`` or JSON game).
    """

    kind: str = "sentence"
    file: str | None = None
    line: int | None = None
    text: str = ""

    def __str__(self) -> str:
        if self.kind == "sentence":
            where = f"{self.file or '<spec>'}:{self.line}" if self.line is not None else ""
            return f'{where} "{self.text}"' if where else f'"{self.text}"'
        return f"[{self.kind}] {self.text}".rstrip()


@dataclass(frozen=True)
class Conjunct:
    formula: Formula
    origin: Origin = field(default_factory=Origin)


@dataclass(frozen=True)
class RegionEncoding:
    """How the robot's region (one of ``regions``, the decomposed pieces) is encoded in system variables.

    ``"binary"``: ``bits`` are ``bit0 .. bit(k-1)``, bit0 the most significant bit (LTLMoP's ``.aut``
    convention); region number ``i`` is the binary number the bits spell. ``"onehot"``: one variable
    per region, ``bits[i]`` true exactly in region ``i``.
    """

    regions: tuple[str, ...]
    bits: tuple[VarName, ...]
    scheme: Literal["binary", "onehot"] = "binary"

    @cached_property
    def _index(self) -> dict[str, int]:
        return {r: i for i, r in enumerate(self.regions)}

    def region_of(self, valuation: Valuation) -> str | None:
        """The region a valuation of the bits names, or ``None`` if it names none."""
        if self.scheme == "onehot":
            on = [
                r for r, b in zip(self.regions, self.bits, strict=True) if valuation.get(b, False)
            ]
            return on[0] if len(on) == 1 else None
        number = 0
        for b in self.bits:
            number = (number << 1) | int(bool(valuation.get(b, False)))
        return self.regions[number] if number < len(self.regions) else None

    def valuation_of(self, region: str) -> dict[VarName, bool]:
        """The bit values that encode ``region``.

        Raises:
            KeyError: if ``region`` is not one of :attr:`regions`.
        """
        index = self._index.get(region, -1)
        if index < 0:
            raise KeyError(region)
        if self.scheme == "onehot":
            return {b: i == index for i, b in enumerate(self.bits)}
        width = len(self.bits)
        return {b: bool((index >> (width - 1 - i)) & 1) for i, b in enumerate(self.bits)}


@dataclass(frozen=True)
class GR1Game:
    """A GR(1) game over Boolean variables, each conjunct tagged with its :class:`Origin`."""

    env_vars: tuple[VarName, ...]
    sys_vars: tuple[VarName, ...]
    env_init: tuple[Conjunct, ...] = ()
    sys_init: tuple[Conjunct, ...] = ()
    env_safety: tuple[Conjunct, ...] = ()
    sys_safety: tuple[Conjunct, ...] = ()
    env_liveness: tuple[Conjunct, ...] = ()
    sys_liveness: tuple[Conjunct, ...] = ()
    region_encoding: RegionEncoding | None = None
    name: str = ""

    def part(self, name: Part) -> tuple[Conjunct, ...]:
        result: tuple[Conjunct, ...] = getattr(self, name)
        return result

    def formula(self, name: Part) -> Formula:
        """The conjunction of one part (``TRUE`` when empty)."""
        return conj(c.formula for c in self.part(name))

    def conjuncts(self) -> list[tuple[Part, Conjunct]]:
        """Every conjunct with the part it belongs to, in part order."""
        return [(p, c) for p in PARTS for c in self.part(p)]
