"""Regions defined by locative phrases: ``near R``, ``within D of R``, ``between A and B``.

They are new regions, named as LTLMoP names them (``parseLP.generateNewRegion``), to be added with
:meth:`RegionMap.with_regions` before decomposing:

* ``near$R$D`` is everything within distance D of R, R included (LTLMoP's
  ``findRegionNear(mode="overEstimate")`` offsets R outward by D). ``near R`` means D = 50, in the
  map's units (LTLMoP's pixels); ``within D of R`` gives the same name with its own D.
* ``between$A$and$B$`` is the convex hull of A and B minus A minus B (``findRegionBetween``).
"""

from __future__ import annotations

from shapely.geometry import Polygon

from fprimepy.errors import InputError, Location
from fprimepy.maps.types import Color, Region, RegionMap

__all__ = ("DEFAULT_NEAR_DISTANCE", "between", "near", "within")

#: LTLMoP's ``near`` distance (``parseLP.py``: 50 px)
DEFAULT_NEAR_DISTANCE = 50.0
#: segments per quarter circle at the rounded corners of a ``near`` region
_QUAD_SEGMENTS = 2


def _region(region_map: RegionMap, region: str | Region) -> Region:
    return region_map.region(region) if isinstance(region, str) else region


def _inverse(color: Color) -> Color:
    """LTLMoP colours a derived region with the inverse of its source's colour."""
    return (255 - color[0], 255 - color[1], 255 - color[2])


def _number(distance: float) -> str:
    return str(int(distance)) if float(distance).is_integer() else str(distance)


def within(region_map: RegionMap, region: str | Region, distance: float) -> Region:
    """The region within ``distance`` of ``region`` (itself included), named ``near$R$D``."""
    source = _region(region_map, region)
    if distance <= 0:
        raise InputError(
            f"the distance from '{source.name}' must be positive, not {_number(distance)}",
            Location(region_map.source) if region_map.source else None,
        )
    grown = source.polygon.buffer(distance, quad_segs=_QUAD_SEGMENTS)
    return Region(f"near${source.name}${_number(distance)}", grown, False, _inverse(source.color))


def near(
    region_map: RegionMap, region: str | Region, distance: float = DEFAULT_NEAR_DISTANCE
) -> Region:
    """``near R``: :func:`within` at LTLMoP's default distance of 50 map units."""
    return within(region_map, region, distance)


def between(region_map: RegionMap, a: str | Region, b: str | Region) -> Region:
    """The region between ``a`` and ``b``: hull(a | b) - a - b, named ``between$A$and$B$``.

    When the difference falls apart (a and b overlap or touch), the largest part is kept, as LTLMoP
    keeps one contour.
    """
    first, second = _region(region_map, a), _region(region_map, b)
    union = first.polygon.union(second.polygon)
    gap = union.convex_hull.difference(first.polygon).difference(second.polygon)
    parts = [g for g in getattr(gap, "geoms", [gap]) if isinstance(g, Polygon) and g.area > 0]
    if not parts:
        raise InputError(
            f"there is nothing between '{first.name}' and '{second.name}'",
            Location(region_map.source) if region_map.source else None,
        )
    largest = max(parts, key=lambda g: float(g.area))
    return Region(f"between${first.name}$and${second.name}$", largest, False, (128, 128, 128))
