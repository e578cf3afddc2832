"""YAML that remembers where every value came from, so errors can name the file and line."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from fprimepy.errors import InputError, Location
from fprimepy.reading import YamlLoader, read_text, yaml_error

__all__ = ("LineDict", "LineList", "load_yaml", "location_of")


class LineDict(dict[str, Any]):
    """A mapping read from YAML; ``lines[key]`` is the 1-based (line, column) of the key."""

    line: int = 0
    col: int = 0
    lines: dict[str, tuple[int, int]]


class LineList(list[Any]):
    """A sequence read from YAML; ``lines[i]`` is the (line, column) of item ``i``."""

    line: int = 0
    col: int = 0
    lines: list[tuple[int, int]]


class _Loader(YamlLoader):
    source: str = "<yaml>"


def _mapping(loader: _Loader, node: yaml.MappingNode) -> LineDict:
    result = LineDict()
    result.line, result.col = node.start_mark.line + 1, node.start_mark.column + 1
    result.lines = {}
    for key_node, value_node in node.value:
        where = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
        if not isinstance(key_node, yaml.ScalarNode):
            raise InputError(
                "a key must be a single value, not a list or a mapping",
                Location(loader.source, *where),
            )
        key = loader.construct_object(key_node, deep=True)
        if key in result:
            first = result.lines[key][0]
            raise InputError(
                f"duplicate key {key!r} (first defined on line {first})",
                Location(loader.source, *where),
            )
        result[key] = loader.construct_object(value_node, deep=True)
        result.lines[key] = where
    return result


def _sequence(loader: _Loader, node: yaml.SequenceNode) -> LineList:
    result = LineList(loader.construct_object(child, deep=True) for child in node.value)
    result.line, result.col = node.start_mark.line + 1, node.start_mark.column + 1
    result.lines = [(c.start_mark.line + 1, c.start_mark.column + 1) for c in node.value]
    return result


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _sequence)


def load_yaml(path: Path | str, text: str | None = None) -> Any:
    """Parse a YAML file (read with :func:`~fprimepy.reading.read_text`, composed with the limits of
    :class:`~fprimepy.reading.YamlLoader`); malformed YAML raises :class:`InputError` with its line
    and column."""
    source = str(path)
    if text is None:
        text = read_text(path)
    loader = _Loader(text)
    loader.source = source
    try:
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        raise yaml_error(exc, source, text, "malformed YAML") from None
    finally:
        loader.dispose()


def _step(node: Any, key: int | str) -> tuple[tuple[int, int], Any] | None:
    """The position of ``node[key]`` and the value there, if ``node`` is from YAML and has it."""
    if isinstance(node, LineDict) and isinstance(key, str) and key in node:
        return node.lines[key], node[key]
    if isinstance(node, LineList) and isinstance(key, int) and 0 <= key < len(node):
        return node.lines[key], node[key]
    return None


def location_of(source: str, data: Any, path: tuple[int | str, ...]) -> Location:
    """The location of the value at ``path`` (keys and indices) inside ``data``, as near as known."""
    line, col = getattr(data, "line", None), getattr(data, "col", None)
    node = data
    for key in path:
        step = _step(node, key)
        if step is None:
            break
        (line, col), node = step
    return Location(source, line, col)
