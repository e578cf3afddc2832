"""LTLMoP ``.regions`` files: read in both the JSON form and the legacy tab-separated form, and
written (a decomposition, as ``<name>_decomposed.regions``, in the JSON form).

The file is a sequence of ``Key: # comment`` headers, each followed by its data lines
(LTLMoP's ``fileMethods.readFromFile``). ``Regions`` holds either a JSON list of region objects
(``name``, ``color``, ``type`` rect|poly, ``position``, ``size``, ``points``, ``holeList``) or one
tab-separated line per region (``Name Type PosX PosY Width Height R G B x1 y1 x2 y2 ...``). Points
are pixels relative to ``position``, y growing downward; here they become absolute with y up.

Writing: LTLMoP's executor finds a piece's exits by identical faces in ``Transitions``, so shared
boundaries are first split at each other's vertices (LTLMoP's ``splitSubfaces``): every shared
face is then an edge of both pieces. Points are written clockwise in pixel orientation (y down),
relative to the bounding box's top-left ``position``, as ``regions.py::writeFile`` does.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from fprimepy.errors import InputError, Location
from fprimepy.maps.adjacency import map_scale
from fprimepy.maps.polygons import make_polygon
from fprimepy.maps.types import Color, Decomposition, Region, RegionMap, Transition, unknown_name
from fprimepy.reading import load_json, read_text

__all__ = ("parse_regions", "read_regions", "regions_text")

XY = tuple[float, float]
_HEADER = re.compile(r"^(\w+):\s*(?:#.*)?$")


@dataclass(frozen=True)
class _Line:
    number: int
    text: str


@dataclass(frozen=True)
class _Raw:
    """One region as written in the file, before it becomes a polygon."""

    name: str
    shell: list[XY]
    holes: list[list[XY]]
    color: Color
    obstacle: bool
    line: _Line


def _sections(text: str) -> dict[str, list[_Line]]:
    sections: dict[str, list[_Line]] = {}
    current: list[_Line] | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        header = _HEADER.match(line)
        if header:
            current = sections.setdefault(header.group(1), [])
        elif current is not None:
            current.append(_Line(number, raw.rstrip("\n")))
    return sections


def _absolute(position: XY, points: list[Any]) -> list[XY]:
    px, py = position
    result = [(float(x) + px, -(float(y) + py)) for x, y in points]
    if not all(math.isfinite(v) for point in result for v in point):
        raise ValueError("a coordinate is not a finite number")
    return result


def _rect(position: XY, size: XY) -> list[XY]:
    w, h = size
    return _absolute(position, [(0, 0), (w, 0), (w, h), (0, h)])


def _json_regions(lines: list[_Line], file: str) -> list[_Raw]:
    text = "\n".join(line.text for line in lines)
    try:
        data = load_json(text)
    except InputError as exc:  # its line is one of the section's
        at = exc.location.line if exc.location is not None and exc.location.line else 1
        line = lines[min(at, len(lines)) - 1]
        message = exc.message.replace("not valid JSON", "Regions is not valid JSON")
        raise InputError(message, Location(file, line.number), source_line=line.text) from None
    if not isinstance(data, list):
        raise InputError("Regions must be a JSON list", Location(file, lines[0].number))
    result = []
    for item in data:
        try:
            name = str(item["name"])
            line = next(
                (ln for ln in lines if '"name"' in ln.text and f'"{name}"' in ln.text), lines[0]
            )
            position = (float(item["position"][0]), float(item["position"][1]))
            if str(item.get("type", "poly")).lower() == "rect":
                size = (float(item["size"][0]), float(item["size"][1]))
                shell, holes = _rect(position, size), []
            else:
                shell = _absolute(position, item["points"])
                holes = [_absolute(position, hole) for hole in item.get("holeList", [])]
            red, green, blue = (int(c) for c in item.get("color", (160, 160, 160)))
        except (KeyError, TypeError, ValueError, IndexError, OverflowError) as exc:
            raise InputError(
                f"bad region entry in Regions: {exc!r}", Location(file, lines[0].number)
            ) from None
        obstacle = bool(item.get("isObstacle", False))
        result.append(_Raw(name, shell, holes, (red, green, blue), obstacle, line))
    return result


def _legacy_regions(lines: list[_Line], file: str) -> list[_Raw]:
    result = []
    for line in lines:
        fields = line.text.strip().split("\t")
        try:
            name, kind = fields[0], fields[1].lower()
            position = (float(fields[2]), float(fields[3]))
            size = (float(fields[4]), float(fields[5]))
            color = (int(fields[6]), int(fields[7]), int(fields[8]))
            if kind == "rect":
                shell = _rect(position, size)
            else:
                numbers = [float(v) for v in fields[9:]]
                if len(numbers) % 2:
                    raise ValueError("odd number of vertex coordinates")
                shell = _absolute(position, list(zip(numbers[::2], numbers[1::2], strict=True)))
        except (IndexError, ValueError) as exc:
            raise InputError(
                f"bad region line: {exc}", Location(file, line.number), source_line=line.text
            ) from None
        result.append(_Raw(name, shell, [], color, False, line))
    return result


def _transitions(lines: list[_Line], file: str) -> tuple[Transition, ...]:
    result = []
    for line in lines:
        fields = line.text.strip().split("\t")
        try:
            numbers = [float(v) for v in fields[2:]]
            if len(fields) < 2 or len(numbers) % 4:
                raise ValueError("expected two names and 4 numbers per face")
        except ValueError as exc:
            raise InputError(
                f"bad transition line: {exc}", Location(file, line.number), source_line=line.text
            ) from None
        faces = tuple(
            ((numbers[i], -numbers[i + 1]), (numbers[i + 2], -numbers[i + 3]))
            for i in range(0, len(numbers), 4)
        )
        result.append(Transition(fields[0], fields[1], faces))
    return tuple(result)


def parse_regions(text: str, file: str) -> RegionMap:
    """The map in the text of an LTLMoP ``.regions`` file (``file`` names it in errors)."""
    sections = _sections(text)
    lines = sections.get("Regions", [])
    if not lines:
        # where the section is missing: at the end of the file
        raise InputError(
            "no Regions section (a 'Regions:' line and the regions after it)",
            Location(file, max(1, len(text.splitlines()))),
        )
    if lines[0].text.lstrip().startswith("["):
        raws = _json_regions(lines, file)
    else:
        raws = _legacy_regions(lines, file)
    names = [raw.name for raw in raws]
    obstacles = set()
    for line in sections.get("Obstacles", []):
        name = line.text.strip()
        if name not in names:
            error = unknown_name("obstacle region", name, names, file)
            raise InputError(error.message, Location(file, line.number), source_line=line.text)
        obstacles.add(name)
    regions: list[Region] = []
    boundary: Region | None = None
    for raw in raws:
        polygon = make_polygon(
            raw.name,
            raw.shell,
            raw.holes,
            location=Location(file, raw.line.number),
            source_line=raw.line.text,
        )
        region = Region(
            raw.name, polygon, raw.obstacle or raw.name in obstacles, raw.color, raw.line.number
        )
        if raw.name.lower() == "boundary" and boundary is None:
            boundary = region
        else:
            regions.append(region)
    return RegionMap(
        regions=tuple(regions),
        boundary=boundary,
        source=file,
        units="px",
        transitions=_transitions(sections.get("Transitions", []), file),
    )


def read_regions(path: Path) -> RegionMap:
    """The map in the LTLMoP ``.regions`` file at ``path``."""
    return parse_regions(read_text(path, what="map"), str(path))


# --------------------------------------------------------------------------- writing

_BANNER = (
    "# This is a region definition file for the LTLMoP toolkit.\n"
    "# Format details are described at the beginning of each section below.\n"
    "# Note that all values are separated by *tabs*.\n"
)


def _on_segment(point: XY, a: XY, b: XY, tolerance: float) -> float | None:
    """The position of ``point`` along a->b (0..1, exclusive) when it lies on the segment."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    if length2 == 0:
        return None
    t = ((point[0] - a[0]) * dx + (point[1] - a[1]) * dy) / length2
    if not 0 < t < 1:
        return None
    closest = (a[0] + t * dx, a[1] + t * dy)
    return t if math.dist(closest, point) <= tolerance else None


def _split_faces(ring: Sequence[XY], others: Sequence[XY], tolerance: float) -> list[XY]:
    """``ring`` with every point of ``others`` that lies on one of its edges inserted."""
    out: list[XY] = []
    for k, a in enumerate(ring):
        b = ring[(k + 1) % len(ring)]
        out.append(a)
        inside = []
        for point in others:
            t = _on_segment(point, a, b, tolerance)
            if (
                t is not None
                and math.dist(point, a) > tolerance
                and math.dist(point, b) > tolerance
            ):
                inside.append((t, point))
        out.extend(point for _, point in sorted(set(inside)))
    return out


def _pixel_ring(polygon: Polygon) -> list[XY]:
    """Clockwise on screen (y down) is clockwise in y-up coordinates with y negated."""
    coords = orient(polygon, -1.0).exterior.coords[:-1]
    return [(float(x), -float(y)) for x, y in coords]


def _number(value: float) -> float | int:
    rounded = round(value, 6)
    return int(rounded) if float(rounded).is_integer() else rounded


def _faces(ring: Sequence[XY]) -> set[frozenset[XY]]:
    return {frozenset((_key(ring[k]), _key(ring[(k + 1) % len(ring)]))) for k in range(len(ring))}


def _key(point: XY) -> XY:
    return (_number(point[0]), _number(point[1]))


def regions_text(decomposition: Decomposition) -> str:
    """The text of a decomposed ``.regions`` file: pieces p1..pN and their shared faces."""
    region_map = decomposition.region_map
    colors = {r.name: r.color for r in region_map.regions}
    bounds = region_map.boundary.polygon.bounds if region_map.boundary else (0.0, 0.0, 1.0, 1.0)
    tolerance = 1e-7 * map_scale(bounds)
    rings = {p.name: _pixel_ring(p.polygon) for p in decomposition.pieces}
    graph = decomposition.adjacency
    split = {
        name: _split_faces(
            ring, [pt for other in graph.neighbors(name) for pt in rings[other]], tolerance
        )
        for name, ring in rings.items()
    }
    entries = []
    for piece in decomposition.pieces:
        ring = split[piece.name]
        left = min(x for x, _ in ring)
        top = min(y for _, y in ring)
        names = region_map.ordered(piece.regions)
        entries.append(
            {
                "name": piece.name,
                "color": list(colors[names[0]]) if names else [192, 192, 192],
                "holeList": [],
                "points": [[_number(x - left), _number(y - top)] for x, y in ring],
                "position": [_number(left), _number(top)],
                "type": "poly",
                "size": [
                    _number(max(x for x, _ in ring) - left),
                    _number(max(y for _, y in ring) - top),
                ],
            }
        )
    transitions = []
    order = list(decomposition.piece_names)
    for a, b in sorted(graph.edges, key=lambda e: sorted(order.index(n) for n in e)):
        first, second = sorted((a, b), key=order.index)
        shared = _faces(split[first]) & _faces(split[second])
        numbers = [str(v) for face in sorted(map(sorted, shared)) for pt in face for v in pt]
        if numbers:
            transitions.append("\t".join([first, second, *numbers]))
    return (
        _BANNER
        + "\nBackground: # Relative path of background image file\nNone\n"
        + "\nCalibrationPoints: # Vertices to use for map calibration: "
        + "(vertex_region_name, vertex_index)\n"
        + "\nObstacles: # Names of regions to treat as obstacles\n"
        + "\nRegions: # Stored as JSON string\n"
        + json.dumps(entries, indent=4)
        + "\n\nTransitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces "
        + "(face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)\n"
        + "".join(line + "\n" for line in transitions)
    )
