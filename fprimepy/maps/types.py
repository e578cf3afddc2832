"""The data of a map: regions, the map itself, and its decomposition into pieces.

Coordinates are planar with y pointing up. Native maps are metric; LTLMoP maps keep their pixel
units with the y axis flipped (``y = -y_pixel``), so distances such as LTLMoP's ``near`` default of
50 px keep their meaning.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import networkx as nx
from rich.console import Console, ConsoleOptions, RenderResult
from rich.table import Table
from shapely.geometry import Point, Polygon

from fprimepy.errors import InputError, Location

__all__ = ("OTHERS", "Color", "Decomposition", "Piece", "Region", "RegionMap", "Transition")

#: The mapping key of the free-space pieces that lie in no named region (LTLMoP's name).
OTHERS = "others"

Color = tuple[int, int, int]
XY = tuple[float, float]


def unknown_name(kind: str, name: str, known: list[str], source: str | None) -> InputError:
    """The error for a name that is not there, with the closest known name suggested."""
    close = difflib.get_close_matches(name, known, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return InputError(f"unknown {kind} '{name}'{hint}", Location(source) if source else None)


@dataclass(frozen=True)
class Region:
    """A named polygon of a map; obstacles are removed when the map is decomposed."""

    name: str
    polygon: Polygon
    obstacle: bool = False
    color: Color = (160, 160, 160)
    #: the line of the map file that defines the region, for error messages
    line: int | None = field(default=None, compare=False)

    @property
    def area(self) -> float:
        return float(self.polygon.area)


@dataclass(frozen=True)
class Transition:
    """A transition recorded in an LTLMoP map: the faces two regions share (absolute, y up)."""

    a: str
    b: str
    faces: tuple[tuple[XY, XY], ...]


@dataclass(frozen=True)
class RegionMap:
    """Regions inside a boundary. ``boundary`` is ``None`` only for LTLMoP maps that have none."""

    regions: tuple[Region, ...]
    boundary: Region | None
    source: str | None = None
    units: str = "m"
    transitions: tuple[Transition, ...] = ()

    def __post_init__(self) -> None:
        seen: set[str] = set()
        for region in self.regions:
            if region.name == OTHERS:
                raise InputError(
                    f"'{OTHERS}' is reserved for the free space; rename the region",
                    Location(self.source, region.line),
                )
            if region.name in seen:
                raise InputError(
                    f"duplicate region name '{region.name}'", Location(self.source, region.line)
                )
            seen.add(region.name)

    @property
    def names(self) -> tuple[str, ...]:
        """The names of all regions, obstacles included, in file order."""
        return tuple(r.name for r in self.regions)

    @property
    def obstacles(self) -> tuple[Region, ...]:
        return tuple(r for r in self.regions if r.obstacle)

    @property
    def free_regions(self) -> tuple[Region, ...]:
        """The regions that are not obstacles: the ones that become propositions."""
        return tuple(r for r in self.regions if not r.obstacle)

    def __contains__(self, name: object) -> bool:
        return any(r.name == name for r in self.regions)

    def __iter__(self) -> Iterator[Region]:
        return iter(self.regions)

    def __len__(self) -> int:
        return len(self.regions)

    def region(self, name: str) -> Region:
        """The region called ``name``; an unknown name is an :class:`InputError`."""
        for region in self.regions:
            if region.name == name:
                return region
        raise unknown_name("region", name, list(self.names), self.source)

    def ordered(self, names: frozenset[str] | set[str]) -> list[str]:
        """``names`` in the order of the map's regions (unknown names last, sorted)."""
        order = {name: i for i, name in enumerate(self.names)}
        return sorted(names, key=lambda n: (order.get(n, len(order)), n))

    def with_regions(self, *regions: Region) -> RegionMap:
        """A copy with ``regions`` added; a region with an existing name replaces that one."""
        new = {r.name: r for r in regions}
        kept = [new.pop(r.name) if r.name in new else r for r in self.regions]
        return RegionMap(
            regions=(*kept, *new.values()),
            boundary=self.boundary,
            source=self.source,
            units=self.units,
            transitions=self.transitions,
        )

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        title = f"{len(self.regions)} regions" + (f" of {self.source}" if self.source else "")
        table = Table(title=title)
        table.add_column("region")
        table.add_column("kind")
        table.add_column("area", justify="right")
        table.add_column("vertices", justify="right")
        shapes = list(self.regions)
        if self.boundary is not None:
            shapes.insert(0, self.boundary)
        for region in shapes:
            kind = "boundary" if region is self.boundary else "obstacle" if region.obstacle else ""
            vertices = len(region.polygon.exterior.coords) - 1
            table.add_row(region.name, kind, f"{region.area:.1f}", str(vertices))
        yield table


@dataclass(frozen=True)
class Piece:
    """A convex, non-overlapping part of the map after decomposition.

    ``point`` is a point inside the piece that motion aims for; ``regions`` are the named regions
    the piece belongs to (empty for free space, the ``others`` pieces).
    """

    name: str
    polygon: Polygon
    point: XY
    regions: frozenset[str]

    @property
    def area(self) -> float:
        return float(self.polygon.area)


@dataclass(frozen=True, eq=False)
class Decomposition:
    """Pieces p1..pN, the region -> pieces mapping (with ``others``) and the adjacency graph.

    An edge of ``adjacency`` means the two pieces share a boundary of positive length; its
    attributes are ``face`` (the shared boundary), ``length`` and ``weight`` (the distance between
    the pieces' points, used by :meth:`path`).
    """

    pieces: tuple[Piece, ...]
    mapping: dict[str, tuple[str, ...]]
    adjacency: nx.Graph
    region_map: RegionMap
    decomposed: bool = True

    @property
    def region_names(self) -> tuple[str, ...]:
        """The named regions (the mapping's keys without ``others``), in map order."""
        return tuple(name for name in self.mapping if name != OTHERS)

    @property
    def piece_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.pieces)

    def renamed(self, names: Mapping[str, str]) -> Decomposition:
        """The same decomposition with pieces renamed (``names``: old -> new; the others stay).

        The pieces keep their order (so their region encoding), their mapping and adjacency.

        Raises:
            ValueError: if two pieces would end up with the same name.
        """
        new = [names.get(p.name, p.name) for p in self.pieces]
        if len(set(new)) != len(new):
            raise ValueError(f"renaming gives two pieces the same name: {new}")
        pieces = tuple(replace(p, name=n) for p, n in zip(self.pieces, new, strict=True))
        mapping = {k: tuple(names.get(p, p) for p in v) for k, v in self.mapping.items()}
        graph = nx.relabel_nodes(self.adjacency, dict(names), copy=True)
        return Decomposition(pieces, mapping, graph, self.region_map, self.decomposed)

    def piece(self, name: str) -> Piece:
        """The piece called ``name``; an unknown name is an :class:`InputError`."""
        for piece in self.pieces:
            if piece.name == name:
                return piece
        raise unknown_name("piece", name, list(self.piece_names), self.region_map.source)

    def pieces_of(self, region: str) -> tuple[Piece, ...]:
        """The pieces that make up ``region`` (``others`` gives the free-space pieces)."""
        if region not in self.mapping:
            raise unknown_name("region", region, list(self.mapping), self.region_map.source)
        return tuple(self.piece(name) for name in self.mapping[region])

    def neighbours(self, name: str) -> tuple[str, ...]:
        """The pieces adjacent to piece ``name``, in piece order."""
        self.piece(name)
        near = set(self.adjacency.neighbors(name))
        return tuple(n for n in self.piece_names if n in near)

    def face(self, a: str, b: str) -> Any:
        """The boundary pieces ``a`` and ``b`` share (a shapely line), or ``None``."""
        self.piece(a)
        self.piece(b)
        if not self.adjacency.has_edge(a, b):
            return None
        return self.adjacency.edges[a, b]["face"]

    def locate(self, x: float, y: float) -> Piece | None:
        """The piece that contains the point (x, y), or ``None`` outside every piece."""
        point = Point(x, y)
        for piece in self.pieces:
            if piece.polygon.covers(point):
                return piece
        return None

    def path(self, from_piece: str, to_piece: str, *, avoid: Iterable[str] = ()) -> list[str]:
        """The shortest chain of adjacent pieces from one piece to another, both included.

        Edges are weighted by the distance between the pieces' points (Dijkstra). Pieces of the
        regions in ``avoid`` (say, ``nofly`` for a drone) are not passed through.
        """
        self.piece(from_piece)
        self.piece(to_piece)
        avoided = set(avoid)
        for region in avoided:
            self.pieces_of(region)
        allowed = [
            p.name
            for p in self.pieces
            if p.name in (from_piece, to_piece) or not (p.regions & avoided)
        ]
        try:
            route: list[str] = nx.shortest_path(
                self.adjacency.subgraph(allowed), from_piece, to_piece, weight="weight"
            )
        except nx.NetworkXNoPath:
            around = f" avoiding {', '.join(sorted(avoided))}" if avoided else ""
            raise InputError(
                f"no path from {from_piece} to {to_piece}{around}: the map is not connected there",
                Location(self.region_map.source) if self.region_map.source else None,
            ) from None
        return route

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        title = f"{len(self.pieces)} pieces"
        if self.region_map.source:
            title += f" of {self.region_map.source}"
        table = Table(title=title)
        table.add_column("piece")
        table.add_column("regions")
        table.add_column("area", justify="right")
        table.add_column("neighbours")
        for piece in self.pieces:
            table.add_row(
                piece.name,
                ", ".join(self.region_map.ordered(piece.regions)) or OTHERS,
                f"{piece.area:.1f}",
                " ".join(self.neighbours(piece.name)),
            )
        yield table
