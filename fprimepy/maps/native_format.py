"""fprimepy's own map files: YAML (with line numbers in errors) and GeoJSON.

YAML, metric coordinates with y up::

    units: m                      # optional, default m
    description: free text        # optional
    boundary: [[0, 0], [600, 0], [600, 450], [0, 450]]
    regions:
      - name: left
        points: [[0, 150], [300, 150], [300, 300], [0, 300]]
        holes: []                 # optional, a list of point lists
        color: "#4c72b0"          # optional, "#rrggbb" or [r, g, b]
        obstacle: false           # optional

``boundary`` may also be a mapping with ``points`` and ``color``. GeoJSON: a FeatureCollection of
Polygon features whose ``name`` property names them; the feature called ``boundary`` is the
boundary, ``obstacle`` and ``color`` are optional properties.
"""

from __future__ import annotations

import difflib
import math
import re
from pathlib import Path
from typing import Any

import yaml

from fprimepy.errors import InputError, Location
from fprimepy.maps.polygons import make_polygon
from fprimepy.maps.types import Color, Region, RegionMap
from fprimepy.reading import compose_yaml, load_json, read_text, yaml_error

__all__ = ("parse_geojson", "parse_yaml", "read_geojson", "read_yaml")

XY = tuple[float, float]
_NAME = re.compile(r"[A-Za-z_]\w*")
_TOP_KEYS = ("boundary", "description", "name", "regions", "units")
_REGION_KEYS = ("color", "holes", "name", "obstacle", "points")
_DEFAULT_COLORS: tuple[Color, ...] = (
    (76, 114, 176),
    (221, 132, 82),
    (85, 168, 104),
    (196, 78, 82),
    (129, 114, 179),
    (147, 120, 96),
    (218, 139, 195),
    (204, 185, 116),
    (100, 181, 205),
)


class _Yaml:
    """Walks a composed YAML node tree, so every error can name its line."""

    def __init__(self, text: str, file: str) -> None:
        self.file = file
        self.lines = text.splitlines()
        self.text = text
        self.loader: Any = None  # the loader that composed the tree, to construct values with

    def root(self) -> yaml.Node:
        try:
            self.loader, node = compose_yaml(self.text)
        except yaml.YAMLError as exc:
            raise yaml_error(exc, self.file, self.text) from None
        if node is None:
            raise InputError("empty map file", Location(self.file, 1))
        return node

    def error(self, message: str, node: yaml.Node) -> InputError:
        line = node.start_mark.line
        source = self.lines[line] if line < len(self.lines) else None
        return InputError(
            message,
            Location(self.file, line + 1, node.start_mark.column + 1),
            source_line=source,
        )

    def mapping(self, node: yaml.Node, what: str, keys: tuple[str, ...]) -> dict[str, yaml.Node]:
        if not isinstance(node, yaml.MappingNode):
            raise self.error(f"{what} must be a mapping", node)
        result: dict[str, yaml.Node] = {}
        for key, value in node.value:
            name = str(self.scalar(key, f"a key of {what}"))
            if name not in keys:
                close = difflib.get_close_matches(name, keys, n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise self.error(f"unknown key '{name}' in {what}{hint}", key)
            result[name] = value
        return result

    def sequence(self, node: yaml.Node, what: str) -> list[yaml.Node]:
        if not isinstance(node, yaml.SequenceNode):
            raise self.error(f"{what} must be a list", node)
        return list(node.value)

    def scalar(self, node: yaml.Node, what: str) -> Any:
        if not isinstance(node, yaml.ScalarNode):
            raise self.error(f"{what} must be a single value", node)
        try:
            return self.loader.construct_object(node)
        except yaml.YAMLError as exc:
            raise yaml_error(exc, self.file, self.text) from None

    def points(self, node: yaml.Node, what: str) -> list[XY]:
        result = []
        for item in self.sequence(node, what):
            pair = self.sequence(item, f"a point of {what}")
            values = [self.scalar(v, f"a coordinate of {what}") for v in pair]
            if len(values) != 2 or not all(_is_finite(v) for v in values):
                raise self.error(f"a point of {what} must be [x, y] finite numbers", item)
            result.append((float(values[0]), float(values[1])))
        return result

    def color(self, node: yaml.Node, what: str) -> Color:
        if isinstance(node, yaml.ScalarNode):
            return _parse_color(self.scalar(node, what), lambda m: self.error(m, node))
        values = [self.scalar(v, what) for v in self.sequence(node, what)]
        return _parse_color(values, lambda m: self.error(m, node))


def _is_finite(value: object) -> bool:
    """A number that is a coordinate: finite, and not too large for a float."""
    if not isinstance(value, int | float) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def _parse_color(value: object, fail: Any) -> Color:
    if isinstance(value, str) and len(value) == 7 and value.startswith("#"):
        digits = value[1:].lower()
        if all(c in "0123456789abcdef" for c in digits):
            return (int(digits[0:2], 16), int(digits[2:4], 16), int(digits[4:6], 16))
    if (
        isinstance(value, list | tuple)
        and len(value) == 3
        and all(isinstance(c, int) and 0 <= c <= 255 for c in value)
    ):
        return (int(value[0]), int(value[1]), int(value[2]))
    raise fail(f"a color must be '#rrggbb' or [r, g, b] with 0..255, not {value!r}")


def _yaml_region(doc: _Yaml, node: yaml.Node, index: int, is_boundary: bool) -> Region:
    what = "boundary" if is_boundary else f"region {index + 1}"
    if not is_boundary and isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            if isinstance(key, yaml.ScalarNode) and key.value == "name":
                what = f"region '{value.value}'" if isinstance(value, yaml.ScalarNode) else what
    fields: dict[str, yaml.Node]
    if is_boundary and isinstance(node, yaml.SequenceNode):
        fields = {"points": node}
    else:
        fields = doc.mapping(node, what, ("color", "points") if is_boundary else _REGION_KEYS)
    if is_boundary:
        name = "boundary"
    else:
        if "name" not in fields:
            raise doc.error(f"{what} has no name", node)
        name = str(doc.scalar(fields["name"], "a region name"))
        if not _NAME.fullmatch(name):
            raise doc.error(
                f"region name '{name}' must be a letter or '_' followed by letters, digits, '_'",
                fields["name"],
            )
        what = f"region '{name}'"
    if "points" not in fields:
        raise doc.error(f"{what} has no points", node)
    points_node = fields["points"]
    shell = doc.points(points_node, what)
    holes = []
    if "holes" in fields:
        holes = [doc.points(h, f"a hole of {what}") for h in doc.sequence(fields["holes"], "holes")]
    line = points_node.start_mark.line
    polygon = make_polygon(
        name,
        shell,
        holes,
        location=Location(doc.file, line + 1, points_node.start_mark.column + 1),
        source_line=doc.lines[line] if line < len(doc.lines) else None,
    )
    obstacle = False
    if "obstacle" in fields:
        value = doc.scalar(fields["obstacle"], "obstacle")
        if not isinstance(value, bool):
            raise doc.error("obstacle must be true or false", fields["obstacle"])
        obstacle = value
    default = (200, 200, 200) if is_boundary else _DEFAULT_COLORS[index % len(_DEFAULT_COLORS)]
    color = doc.color(fields["color"], "color") if "color" in fields else default
    return Region(name, polygon, obstacle, color, node.start_mark.line + 1)


def parse_yaml(text: str, file: str) -> RegionMap:
    """The map in the text of a native YAML map file (``file`` names it in errors)."""
    doc = _Yaml(text, file)
    root = doc.root()
    top = doc.mapping(root, "the map", _TOP_KEYS)
    if "boundary" not in top:
        raise InputError("map has no boundary region", Location(file, 1))
    boundary = _yaml_region(doc, top["boundary"], 0, is_boundary=True)
    regions: list[Region] = []
    names: set[str] = set()
    items = doc.sequence(top["regions"], "regions") if "regions" in top else []
    for index, item in enumerate(items):
        region = _yaml_region(doc, item, index, is_boundary=False)
        if region.name in names:
            raise doc.error(f"duplicate region name '{region.name}'", item)
        names.add(region.name)
        if region.name.lower() == "boundary":
            raise doc.error("the boundary is the top-level 'boundary' key, not a region", item)
        regions.append(region)
    units = str(doc.scalar(top["units"], "units")) if "units" in top else "m"
    return RegionMap(tuple(regions), boundary, source=file, units=units)


def _finite_ring(ring: Any) -> list[XY]:
    points = [(float(x), float(y)) for x, y, *_ in ring]
    if not all(math.isfinite(v) for point in points for v in point):
        raise ValueError("a coordinate is not a finite number")
    return points


def parse_geojson(text: str, file: str) -> RegionMap:
    """The map in the text of a GeoJSON FeatureCollection of named Polygons."""
    data = load_json(text, file)
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        raise InputError("a GeoJSON map must be a FeatureCollection", Location(file, 1))
    features = data.get("features", [])
    if not isinstance(features, list):
        raise InputError("'features' of a GeoJSON map must be a list", Location(file, 1))
    lines = text.splitlines()
    boundary: Region | None = None
    regions: list[Region] = []
    for index, feature in enumerate(features):
        if not isinstance(feature, dict):
            raise InputError(f"feature {index + 1} must be an object", Location(file, 1))
        properties = feature.get("properties") or {}
        geometry = feature.get("geometry") or {}
        name = properties.get("name") if isinstance(properties, dict) else None
        where = f"feature {index + 1}" if name is None else f"feature '{name}'"
        number = next((i for i, t in enumerate(lines, 1) if f'"{name}"' in t), None)
        location = Location(file, number)
        if not isinstance(name, str) or not name:
            raise InputError(f"{where} has no 'name' property", location)
        assert isinstance(properties, dict)
        kind = geometry.get("type") if isinstance(geometry, dict) else None
        if kind != "Polygon" or not isinstance(geometry, dict):
            raise InputError(f"{where} must be a Polygon, not {kind}", location)
        rings = geometry.get("coordinates") or []
        try:
            shell, *holes = [_finite_ring(ring) for ring in rings]
        except (TypeError, ValueError, OverflowError):
            raise InputError(f"{where} has malformed coordinates", location) from None
        polygon = make_polygon(name, shell, holes, location=location)
        color = _parse_color(
            properties.get("color", list(_DEFAULT_COLORS[index % len(_DEFAULT_COLORS)])),
            lambda m, loc=location: InputError(m, loc),
        )
        region = Region(name, polygon, bool(properties.get("obstacle", False)), color, number)
        if name.lower() == "boundary":
            boundary = region
        elif any(r.name == name for r in regions):
            raise InputError(f"duplicate region name '{name}'", location)
        else:
            regions.append(region)
    if boundary is None:
        raise InputError("map has no boundary region", Location(file, 1))
    return RegionMap(tuple(regions), boundary, source=file, units=str(data.get("units", "m")))


def read_yaml(path: Path) -> RegionMap:
    return parse_yaml(read_text(path, what="map"), str(path))


def read_geojson(path: Path) -> RegionMap:
    return parse_geojson(read_text(path, what="map"), str(path))
