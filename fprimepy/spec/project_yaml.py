"""The native YAML project file and the GR(1) YAML file (see :mod:`fprimepy.spec.project`).

Every error names the file and the line of the offending key (from the composed YAML nodes).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import yaml

from fprimepy.errors import InputError, Location
from fprimepy.reading import compose_yaml, read_text, yaml_error
from fprimepy.spec.project import (
    ACTION_KINDS,
    GR1_KEYS,
    OPTION_KEYS,
    PROJECT_KEYS,
    Action,
    Options,
    ParserKind,
    Project,
    SourceText,
)

__all__ = ("read_project_yaml",)

_STR_TAG = "tag:yaml.org,2002:str"


def _line_of(node: yaml.Node | None, key: str) -> tuple[int, int] | None:
    """The (line, column) of ``key``'s value in a composed YAML mapping, 1-based."""
    if not isinstance(node, yaml.MappingNode):
        return None
    for k, v in node.value:
        if isinstance(k, yaml.ScalarNode) and k.value == key:
            return v.start_mark.line + 1, v.start_mark.column + 1
    return None


def _node_of(node: yaml.Node | None, key: str) -> yaml.Node | None:
    if not isinstance(node, yaml.MappingNode):
        return None
    for k, v in node.value:
        if isinstance(k, yaml.ScalarNode) and k.value == key:
            found: yaml.Node = v
            return found
    return None


class _Yaml:
    """A YAML document with the positions of its keys, for messages that point into the file."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.file = str(path)
        self.raw = read_text(path, what="project")
        self.lines = self.raw.splitlines()
        try:
            loader, self.node = compose_yaml(self.raw)
            data = loader.construct_document(self.node) if self.node is not None else None
        except yaml.YAMLError as exc:
            raise yaml_error(exc, self.file, self.raw) from None
        if not isinstance(data, dict):
            raise InputError(
                "a project file is a YAML mapping (key: value)", Location(self.file, 1, 1)
            )
        for key_node, _ in self.node.value if isinstance(self.node, yaml.MappingNode) else ():
            if not isinstance(key_node, yaml.ScalarNode) or key_node.tag != _STR_TAG:
                raise InputError(
                    "a key of a project file is a name",
                    Location(
                        self.file, key_node.start_mark.line + 1, key_node.start_mark.column + 1
                    ),
                    source_line=self._line(key_node.start_mark.line + 1),
                )
        self.data: dict[str, Any] = data

    def _line(self, line: int | None) -> str | None:
        return self.lines[line - 1] if line and line <= len(self.lines) else None

    def error(self, message: str, key: str) -> InputError:
        where = _line_of(self.node, key)
        line, col = where if where else (None, None)
        source = self.lines[line - 1] if line and line <= len(self.lines) else None
        return InputError(message, Location(self.file, line, col), source_line=source)

    def names(self, key: str) -> tuple[str, ...]:
        value = self.data.get(key) or []
        if isinstance(value, str):
            value = [v.strip() for v in value.split(",") if v.strip()]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(f"'{key}' is a list of names", key)
        return tuple(value)


def _actions(doc: _Yaml) -> tuple[Action, ...]:
    value = doc.data.get("actions") or []
    items: list[tuple[str, Any]] = []
    if isinstance(value, dict):
        items = list(value.items())
    elif isinstance(value, list):
        for item in value:
            if isinstance(item, str):
                items.append((item, None))
            elif isinstance(item, dict) and "name" in item:
                items.append((str(item["name"]), item.get("kind")))
            elif isinstance(item, dict) and len(item) == 1:
                items.append(next(iter(item.items())))
            else:
                raise doc.error(
                    "an action is a name, 'name: kind' or {name: ..., kind: ...}", "actions"
                )
    else:
        raise doc.error("'actions' is a list of actions", "actions")
    result = []
    for name, kind in items:
        kind = kind or "async_interruptible"
        if kind not in ACTION_KINDS:
            raise doc.error(
                f"action {name!r} has unknown kind {kind!r} (expected {', '.join(ACTION_KINDS)})",
                "actions",
            )
        result.append(Action(str(name), kind))
    return tuple(result)


def _options(doc: _Yaml, default_parser: ParserKind) -> Options:
    raw = doc.data.get("options") or {}
    if not isinstance(raw, dict):
        raise doc.error("'options' is a mapping", "options")
    unknown = set(raw) - OPTION_KEYS
    if unknown:
        raise doc.error(f"unknown option {sorted(unknown, key=str)[0]!r}", "options")
    options = Options(parser=default_parser)
    if "use_region_bit_encoding" in raw:
        options = replace(
            options, region_encoding="binary" if raw["use_region_bit_encoding"] else "onehot"
        )
    choices: dict[str, tuple[Any, ...]] = {
        "parser": ("structured", "ltl", "slurp", "gr1"),
        "region_encoding": ("binary", "onehot"),
        "semantics": ("standard", "robotics"),
    }
    for key in ("parser", "region_encoding", "semantics"):
        if key in raw:
            if raw[key] not in choices[key]:
                raise doc.error(
                    f"option {key} is one of {', '.join(choices[key])}, not {raw[key]!r}", "options"
                )
            options = replace(options, **{key: raw[key]})
    for key in ("decompose", "convexify", "fastslow"):
        if key in raw:
            if not isinstance(raw[key], bool):
                raise doc.error(f"option {key} is true or false", "options")
            options = replace(options, **{key: raw[key]})
    return options


def _specification(doc: _Yaml) -> tuple[SourceText, Path | None]:
    value = doc.data.get("specification")
    if value is None:
        return SourceText(doc.file, ()), None
    if not isinstance(value, str):
        raise doc.error("'specification' is a file name or the sentences as text", "specification")
    node = _node_of(doc.node, "specification")
    if "\n" not in value.strip() and isinstance(node, yaml.ScalarNode) and node.style is None:
        spec_path = doc.path.parent / value.strip()
        if spec_path.suffix in (".txt", ".ltl", ".se") or spec_path.is_file():
            if not spec_path.is_file():
                raise doc.error(f"no such specification file {value.strip()!r}", "specification")
            text = read_text(spec_path, what="specification")
            return SourceText.of(text, str(spec_path)), spec_path
    assert isinstance(node, yaml.ScalarNode)
    if node.style in ("|", ">"):
        # the raw lines of the block: columns stay those of the project file
        first = node.start_mark.line + 1
        last = node.end_mark.line
        lines = tuple((n + 1, doc.lines[n]) for n in range(first, min(last, len(doc.lines))))
        return SourceText(doc.file, lines), None
    return SourceText.of(value, doc.file, node.start_mark.line + 1), None


def _gr1(doc: _Yaml) -> dict[str, tuple[tuple[str, int, int], ...]]:
    parts: dict[str, tuple[tuple[str, int, int], ...]] = {}
    for key in GR1_KEYS:
        value = doc.data.get(key)
        node = _node_of(doc.node, key)
        if value is None:
            parts[key] = ()
            continue
        items: list[tuple[str, int, int]] = []
        if isinstance(value, str | bool | int) and isinstance(node, yaml.ScalarNode):
            items.append((str(value), node.start_mark.line + 1, node.start_mark.column + 1))
        elif isinstance(value, list) and isinstance(node, yaml.SequenceNode):
            for item, item_node in zip(value, node.value, strict=True):
                if not isinstance(item, str | bool | int):
                    raise doc.error(f"'{key}' is a formula or a list of formulas", key)
                column = item_node.start_mark.column + 1
                if isinstance(item_node, yaml.ScalarNode) and item_node.style in ('"', "'"):
                    column += 1
                items.append((str(item), item_node.start_mark.line + 1, column))
        else:
            raise doc.error(f"'{key}' is a formula or a list of formulas", key)
        parts[key] = tuple(items)
    return parts


def _a(noun: str) -> str:
    return f"an {noun}" if noun[0] in "aeiou" else f"a {noun}"


def read_project_yaml(path: Path) -> Project:
    """The project in a native or GR(1) YAML file."""
    doc = _Yaml(path)
    unknown = set(doc.data) - PROJECT_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise doc.error(f"unknown key {key!r} in a project file", key)
    is_gr1 = any(k in doc.data for k in GR1_KEYS)
    options = _options(doc, "gr1" if is_gr1 else "structured")
    sensors = doc.names("sensors") or doc.names("inputs") or doc.names("env_vars")
    if doc.data.get("actions") is not None:
        actions = _actions(doc)
    else:
        actions = tuple(Action(n) for n in doc.names("outputs") or doc.names("sys_vars"))
    map_value = doc.data.get("map")
    if map_value is not None and not isinstance(map_value, str):
        raise doc.error("'map' is the file name of the map", "map")
    map_path = path.parent / map_value if map_value else None
    source, spec_path = _specification(doc)
    name = doc.data.get("name", path.stem)
    if not isinstance(name, str):
        raise doc.error("'name' is a text", "name")
    seen: dict[str, str] = {}
    for kind, names in (
        ("sensor", sensors),
        ("action", tuple(a.name for a in actions)),
        ("custom", doc.names("customs")),
    ):
        for n in names:
            if n in seen:
                raise doc.error(
                    f"{n!r} is declared twice (as {_a(seen[n])} and as {_a(kind)})", kind + "s"
                )
            seen[n] = kind
    return Project(
        name=name,
        sensors=sensors,
        actions=actions,
        customs=doc.names("customs"),
        map_path=map_path,
        source=source,
        options=options,
        path=path,
        spec_path=spec_path,
        gr1=_gr1(doc) if is_gr1 or options.parser == "gr1" else None,
    )
