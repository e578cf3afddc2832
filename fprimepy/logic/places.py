"""The names a person wrote for the pieces of a decomposed map.

A strategy moves between *pieces* (``p3``); a person wrote *regions* (``porch``). Given the
mapping region -> pieces (LTLMoP's RegionMapping, ``CompiledSpec.regions.mapping``,
``Decomposition.mapping``), :class:`PlaceNames` names a piece by its regions, and adds the piece
only when it matters, that is when the regions alone do not say which piece it is::

    names = PlaceNames({"porch": ("p3",), "left": ("p1", "p2"), "others": ()})
    names.name("p3")    # 'porch'
    names.name("p1")    # 'left (p1)'

Locative regions are written as the sentence said them (``between$r1$and$r2$`` -> ``between r1
and r2``, ``near$r1$50`` -> ``near r1``, ``near$r1$30`` -> ``within 30 of r1``); a piece in no
region is one of the ``others``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

__all__ = ("OTHERS", "PlaceNames", "region_label")

#: the mapping key of the pieces in no named region (LTLMoP's name)
OTHERS = "others"
#: LTLMoP's ``near`` distance: ``near R`` is ``within 50 of R`` (``fprimepy.maps.locatives``)
_NEAR = "50"
_BETWEEN = re.compile(r"between\$(.+)\$and\$(.+)\$")
_WITHIN = re.compile(r"near\$(.+)\$([0-9.]+)")


def region_label(name: str) -> str:
    """A region's name as a sentence writes it (locative regions in words)."""
    if m := _BETWEEN.fullmatch(name):
        return f"between {m.group(1)} and {m.group(2)}"
    if m := _WITHIN.fullmatch(name):
        return (
            f"near {m.group(1)}" if m.group(2) == _NEAR else f"within {m.group(2)} of {m.group(1)}"
        )
    return name


class PlaceNames:
    """Region names for pieces, from the mapping region -> pieces.

    A piece whose regions (the set of them) belong to no other piece is named by its regions alone;
    otherwise the piece follows in parentheses. A piece the mapping does not know keeps its name.
    """

    def __init__(self, mapping: Mapping[str, Sequence[str]]) -> None:
        self.mapping = {name: tuple(pieces) for name, pieces in mapping.items()}
        self._regions: dict[str, list[str]] = {}
        for name, pieces in self.mapping.items():
            for piece in pieces:
                self._regions.setdefault(piece, []).append(name)
        alike: dict[tuple[str, ...], int] = {}
        for names in self._regions.values():
            alike[tuple(names)] = alike.get(tuple(names), 0) + 1
        self._alike = alike

    def regions(self, piece: str) -> tuple[str, ...]:
        """The regions ``piece`` lies in (as written in sentences), in the mapping's order."""
        return tuple(region_label(n) for n in self._regions.get(piece, ()))

    def matters(self, piece: str) -> bool:
        """Whether the piece must be named: its regions are those of another piece too."""
        names = self._regions.get(piece)
        return not names or self._alike[tuple(names)] > 1

    def name(self, piece: str) -> str:
        """``porch``; ``porch (p3)`` when the porch has several pieces; ``r1/near r1`` for a
        piece in two regions; the piece itself when the mapping does not know it or the piece is
        the region (an undecomposed map)."""
        regions = self.regions(piece)
        if not regions or regions == (piece,):
            return piece
        text = "/".join(regions)
        return f"{text} ({piece})" if self.matters(piece) else text

    def __call__(self, piece: str) -> str:
        return self.name(piece)

    def pieces(self, region: str) -> tuple[str, ...]:
        """The pieces of the region called ``region`` (its mapping key or its words), or ``()``."""
        if region in self.mapping:
            return self.mapping[region]
        for key, pieces in self.mapping.items():
            if region_label(key) == region:
                return pieces
        return ()
