"""Turning a user's list of vertices into a valid shapely polygon, or a clear error."""

from __future__ import annotations

from collections.abc import Sequence

from shapely.geometry import Polygon
from shapely.validation import explain_validity

from fprimepy.errors import InputError, Location

__all__ = ("clean_ring", "make_polygon")

XY = tuple[float, float]


def clean_ring(points: Sequence[XY]) -> list[XY]:
    """Drop repeated vertices, the closing duplicate and zero-width spikes (a, b, a -> a).

    LTLMoP's region editor leaves such vertices in real maps (``firefighting/floorplan.regions``
    has the spike ``(1, 242), (1, 241), (1, 242)``); they enclose no area, so removing them does not
    change the region.
    """
    ring = [p for i, p in enumerate(points) if i == 0 or p != points[i - 1]]
    if len(ring) > 1 and ring[0] == ring[-1]:
        ring.pop()
    changed = True
    while changed and len(ring) >= 3:
        changed = False
        for i in range(len(ring)):
            before, after = ring[i - 1], ring[(i + 1) % len(ring)]
            if before == after:
                # vertex i is the tip of a spike: remove it and one copy of its base
                del ring[max(i, (i + 1) % len(ring))]
                del ring[min(i, (i + 1) % len(ring))]
                changed = True
                break
    return ring


def make_polygon(
    name: str,
    shell: Sequence[XY],
    holes: Sequence[Sequence[XY]] = (),
    *,
    location: Location | None = None,
    source_line: str | None = None,
) -> Polygon:
    """The polygon of region ``name``; an :class:`InputError` at ``location`` when it is not one."""

    def fail(message: str) -> InputError:
        return InputError(message, location, source_line=source_line)

    outer = clean_ring(shell)
    if len(outer) < 3:
        raise fail(f"region '{name}' has fewer than 3 points ({len(outer)})")
    inner = []
    for k, hole in enumerate(holes):
        ring = clean_ring(hole)
        if len(ring) < 3:
            raise fail(f"hole {k + 1} of region '{name}' has fewer than 3 points ({len(ring)})")
        inner.append(ring)
    polygon = Polygon(outer, inner)
    if not polygon.is_valid:
        raise fail(f"region '{name}' is not a simple polygon: {explain_validity(polygon)}")
    if polygon.area <= 0:
        raise fail(f"region '{name}' has no area")
    return polygon
