"""Where the robot is, in system variables: region encodings and the constraints LTLMoP adds.

Binary encoding (LTLMoP's ``bitEncoding``; ``reference/ltlmop.md`` §1.6): ``ceil(log2(n))`` bits
``bit0 .. bit(k-1)`` over the decomposed pieces in order, bit0 the most significant bit, so that
piece ``i`` is the binary number ``i``. One-hot: one variable per piece. Either way a region
proposition means "in one of the region's pieces".
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

from fprimepy.logic.formula import Formula, Iff, Implies, Next, Var, conj, disj
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.places import PlaceNames
from fprimepy.spec.formulas import literal

__all__ = ("Regions", "make_encoding")


def make_encoding(pieces: Sequence[str], scheme: Literal["binary", "onehot"]) -> RegionEncoding:
    """The encoding of ``pieces``: ``bit0..`` (binary, bit0 the MSB) or one variable per piece."""
    if scheme == "onehot":
        return RegionEncoding(regions=tuple(pieces), bits=tuple(pieces), scheme="onehot")
    width = math.ceil(math.log2(len(pieces))) if len(pieces) > 1 else 0
    return RegionEncoding(
        regions=tuple(pieces), bits=tuple(f"bit{i}" for i in range(width)), scheme="binary"
    )


@dataclass(frozen=True)
class Regions:
    """The map as the lowering sees it: pieces, their encoding, regions -> pieces, adjacency."""

    encoding: RegionEncoding
    mapping: Mapping[str, tuple[str, ...]]
    adjacency: Mapping[str, frozenset[str]]
    #: regions of the map that are not propositions: obstacles and the boundary
    excluded: frozenset[str] = frozenset()
    #: the pieces' codes, made once each: (piece, primed) -> formula
    _codes: dict[tuple[str, bool], Formula] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    @property
    def pieces(self) -> tuple[str, ...]:
        return self.encoding.regions

    @property
    def names(self) -> tuple[str, ...]:
        """The region names a sentence may use (``others`` excluded)."""
        return tuple(r for r in self.mapping if r != "others")

    def piece(self, piece: str, primed: bool = False) -> Formula:
        """The code of one piece: ``(!bit0 & bit1 ...)``, under ``next`` when ``primed``."""
        code = self._codes.get((piece, primed))
        if code is None:
            if self.encoding.scheme == "onehot":
                code = literal(piece, True, primed)
            else:
                values = self.encoding.valuation_of(piece)
                code = conj(literal(bit, values[bit], primed) for bit in self.encoding.bits)
            self._codes[piece, primed] = code
        return code

    def region(self, name: str, primed: bool = False) -> Formula:
        """ "In region ``name``": the disjunction of its pieces' codes."""
        return disj(self.piece(p, primed) for p in self.mapping[name])

    def stay(self) -> Formula:
        """Every region variable keeps its value: ``(next(bit0) <-> bit0) & ...``."""
        return conj(Iff(Next(Var(b)), Var(b)) for b in self.encoding.bits)

    def topology(self) -> Iterable[tuple[str, Formula]]:
        """``[]( code(i) -> next_code(i) | next_code(j) ...)`` for each piece, j adjacent to i
        (in the pieces' order, so that renamed pieces give the same formulas).

        The text names the regions (``from porch go to porch or deck, living``; a piece of a split
        region as ``left (p1)``)."""
        names = PlaceNames(self.mapping)
        order = {p: k for k, p in enumerate(self.pieces)}
        for piece in self.pieces:
            near = self.adjacency.get(piece, frozenset())
            adjacent = sorted((p for p in near if p in order and p != piece), key=order.__getitem__)
            targets = [piece, *adjacent]
            formula = Implies(self.piece(piece), disj(self.piece(t, True) for t in targets))
            here = names.name(piece)
            others = ", ".join(names.name(t) for t in targets[1:]) or "nowhere else"
            yield f"from {here} go to {here} or {others}", formula

    def valid(self, primed: bool) -> Formula:
        """Exactly one piece (one-hot), or a code that names a piece (binary)."""
        if self.encoding.scheme == "onehot":
            return disj(conj(literal(q, q == p, primed) for q in self.pieces) for p in self.pieces)
        return disj(self.piece(p, primed) for p in self.pieces)
