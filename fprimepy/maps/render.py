"""Pictures of a map: the regions as drawn, and the pieces after decomposition, side by side."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import PathPatch
from matplotlib.path import Path as MplPath
from shapely.geometry import Polygon
from shapely.ops import unary_union

from fprimepy.errors import InputError, Location
from fprimepy.files import atomic_path
from fprimepy.maps.types import Color, Decomposition, RegionMap

__all__ = ("polygon_patch", "render_map", "rgb_of")

_FREE_SPACE = (0.93, 0.93, 0.93)


def rgb_of(color: Color) -> tuple[float, float, float]:
    """A 0-255 RGB colour as matplotlib's 0-1 floats."""
    return (color[0] / 255, color[1] / 255, color[2] / 255)


def polygon_patch(polygon: Polygon, **style: object) -> PathPatch:
    vertices: list[tuple[float, float]] = []
    codes: list[Any] = []
    for ring in (polygon.exterior, *polygon.interiors):
        coords = [(float(x), float(y)) for x, y in ring.coords]
        vertices.extend(coords)
        codes.extend([MplPath.MOVETO] + [MplPath.LINETO] * (len(coords) - 2) + [MplPath.CLOSEPOLY])
    return PathPatch(MplPath(vertices, codes), **style)


def _frame(ax: Axes, region_map: RegionMap, title: str) -> None:
    ax.set_title(title, fontsize=11)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)
    ax.set_xlabel(region_map.units, fontsize=8)
    if region_map.boundary is not None:
        ax.add_patch(
            polygon_patch(region_map.boundary.polygon, facecolor="white", edgecolor="black", lw=1.5)
        )
    ax.autoscale_view()


def _draw_regions(ax: Axes, region_map: RegionMap) -> None:
    _frame(ax, region_map, "map")
    for region in sorted(region_map.regions, key=lambda r: not r.obstacle):
        if region.obstacle:
            style: dict[str, object] = {
                "facecolor": (0.35, 0.35, 0.35, 0.55),
                "edgecolor": "black",
                "hatch": "///",
                "lw": 1.0,
            }
        else:
            style = {
                "facecolor": (*rgb_of(region.color), 0.35),
                "edgecolor": rgb_of(region.color),
                "lw": 1.8,
            }
        ax.add_patch(polygon_patch(region.polygon, **style))
    for region in region_map.regions:
        point = region.polygon.representative_point()
        ax.annotate(
            region.name,
            (point.x, point.y),
            ha="center",
            va="center",
            fontsize=9,
            fontweight="bold",
            parse_math=False,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.75},
        )
    ax.autoscale_view()


def _draw_pieces(ax: Axes, decomposition: Decomposition, route: Sequence[str]) -> None:
    region_map = decomposition.region_map
    kind = "decomposition" if decomposition.decomposed else "regions as pieces"
    _frame(ax, region_map, f"{kind}: {len(decomposition.pieces)} pieces")
    colors = {r.name: rgb_of(r.color) for r in region_map.regions}
    for piece in decomposition.pieces:
        names = region_map.ordered(piece.regions)
        if names:
            # a piece in several regions gets the mean of their colours
            mean = tuple(sum(colors[n][k] for n in names) / len(names) for k in range(3))
            face: tuple[float, ...] = (*mean, 0.3)
        else:
            face = (*_FREE_SPACE, 1.0)
        ax.add_patch(polygon_patch(piece.polygon, facecolor=face, edgecolor="black", lw=0.8))
    for obstacle in region_map.obstacles:
        ax.add_patch(
            polygon_patch(obstacle.polygon, facecolor="none", edgecolor="0.4", hatch="///", lw=0.5)
        )
    for piece in decomposition.pieces:
        names = region_map.ordered(piece.regions)
        label = piece.name + ("\n" + ",\n".join(names) if names else "")
        ax.annotate(
            label,
            piece.point,
            ha="center",
            va="center",
            fontsize=7,
            linespacing=1.0,
            parse_math=False,
            zorder=6,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.6},
        )
    if route:
        xs, ys = zip(*(decomposition.piece(name).point for name in route), strict=True)
        ax.plot(xs, ys, color="crimson", lw=2, marker="o", ms=4, zorder=5)
    ax.autoscale_view()


def render_map(
    region_map: RegionMap,
    decomposition: Decomposition | None,
    path: str | os.PathLike[str],
    *,
    route: Sequence[str] = (),
) -> Path:
    """Write a PNG: the map as drawn (left) and its pieces (right), and return its path.

    ``decomposition`` defaults to :func:`~fprimepy.maps.decompose` of the map. ``route``, a list of
    piece names (e.g. from :meth:`Decomposition.path`), is drawn over the pieces. The file is
    written atomically.
    """
    if decomposition is None:
        from fprimepy.maps.overlay import decompose

        decomposition = decompose(region_map)
    for name in route:
        decomposition.piece(name)
    shapes = [r.polygon for r in region_map.regions]
    if region_map.boundary is not None:
        shapes.append(region_map.boundary.polygon)
    if not shapes:
        raise InputError("the map has no regions to draw", Location(region_map.source))
    minx, miny, maxx, maxy = unary_union(shapes).bounds
    aspect = (maxy - miny) / max(maxx - minx, 1e-9)
    width = 14.0
    figure = Figure(figsize=(width, max(3.5, min(12.0, width / 2 * aspect + 1.2))), dpi=110)
    left, right = figure.subplots(1, 2)
    _draw_regions(left, region_map)
    _draw_pieces(right, decomposition, route)
    if region_map.source:
        source = Path(region_map.source)
        figure.suptitle(f"{source.parent.name}/{source.name}", fontsize=12)
    figure.tight_layout()
    target = Path(path)
    with atomic_path(target) as temporary:
        figure.savefig(temporary, format="png")
    return target
