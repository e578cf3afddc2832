"""LTLMoP's own piece numbers: a decomposition renamed after a ``.spec``'s RegionMapping.

An LTLMoP project records how its map was decomposed (``RegionMapping``: region -> pieces, e.g.
``porch = p3``). The decomposition here cuts the same regions (``tests/maps/test_ltlmop_corpus.py``)
but numbers its pieces in its own order, and its convexification may cut free space into a
different number of pieces. :func:`keep_numbering` gives the pieces LTLMoP's names wherever the
two agree:

* a piece is matched by the set of regions it lies in (``others`` for none): ours and LTLMoP's
  pieces with the same set are paired in order (ours in decomposition order, LTLMoP's by
  number), so a region that both keep as one piece gets LTLMoP's name;
* pieces left over (LTLMoP cut that space into fewer pieces) are numbered after LTLMoP's
  highest number, so no name means two different places.

The order of the pieces, hence the region encoding, is not changed.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence

from fprimepy.maps.types import OTHERS, Decomposition

__all__ = ("keep_numbering", "numbering_of")

_NUMBER = re.compile(r"[A-Za-z_]*?(\d+)")


def _number(name: str) -> int:
    m = _NUMBER.fullmatch(name)
    return int(m.group(1)) if m else -1


def _memberships(mapping: Mapping[str, Sequence[str]]) -> dict[str, frozenset[str]]:
    """Piece -> the regions it lies in (``others`` counts as a region)."""
    regions: dict[str, set[str]] = {}
    for region, pieces in mapping.items():
        for piece in pieces:
            regions.setdefault(piece, set()).add(region)
    return {piece: frozenset(names) for piece, names in regions.items()}


def numbering_of(
    decomposition: Decomposition, region_mapping: Mapping[str, Sequence[str]]
) -> dict[str, str]:
    """Our piece -> LTLMoP's name for it (every piece of ``decomposition``; see the module)."""
    theirs = _memberships(region_mapping)
    ours = _memberships(decomposition.mapping)
    by_set: dict[frozenset[str], list[str]] = {}
    for piece in sorted(theirs, key=lambda p: (_number(p), p)):
        by_set.setdefault(theirs[piece], []).append(piece)
    names: dict[str, str] = {}
    for piece in decomposition.piece_names:
        key = ours.get(piece, frozenset({OTHERS}))
        free = by_set.get(key)
        if free:
            names[piece] = free.pop(0)
    taken = set(names.values()) | set(theirs)
    following = max((_number(p) for p in taken), default=0) + 1
    for piece in decomposition.piece_names:
        if piece in names:
            continue
        while f"p{following}" in taken:
            following += 1
        names[piece] = f"p{following}"
        taken.add(names[piece])
    return names


def keep_numbering(
    decomposition: Decomposition, region_mapping: Mapping[str, Sequence[str]]
) -> Decomposition:
    """``decomposition`` with its pieces named as in LTLMoP's ``region_mapping`` (see the module).

    Without a mapping, or when it names none of the decomposition's regions (a RegionMapping of
    another map), the decomposition is returned as it is.
    """
    known = {r for r, pieces in region_mapping.items() if pieces and r != OTHERS}
    if not decomposition.decomposed or not known & set(decomposition.mapping):
        return decomposition
    return decomposition.renamed(numbering_of(decomposition, region_mapping))
