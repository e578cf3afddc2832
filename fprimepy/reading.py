"""Reading the files users write: strict UTF-8 text, and YAML and JSON within stated limits.

Every loader of a user's text file (specifications, maps, topologies, sequences, dictionaries,
games) reads through here, so that a bad file is an :class:`~fprimepy.errors.InputError` at
``file:line:col`` (exit 2), never a traceback:

* :func:`read_text` reads at most :data:`MAX_TEXT_BYTES` and decodes them with :func:`decode_text`:
  strict UTF-8 (a leading byte order mark is dropped); the first byte that is not UTF-8, and the
  first control character other than tab, line feed and carriage return (NUL, ESC, DEL, C1 ...),
  are reported where they are;
* :class:`YamlLoader` is PyYAML's safe loader with limits: data nested more than :data:`MAX_DEPTH`
  levels (``[`` 10,000 times), aliases that expand to more than :data:`MAX_ALIAS_NODES` nodes
  (the "billion laughs": nine aliases of nine aliases ...) and an alias inside the node it names
  are refused while the document is composed, before anything is built from it;
  :func:`compose_yaml` / :func:`load_yaml` compose with the same limits on libyaml's parser (C)
  when PyYAML has it (a 900-region map: 0.2 s against 1.0 s), and on an error read the text again
  with the Python loader, so that errors have one wording;
* :func:`load_json` parses JSON with the same nesting limit.

The limits are far above what any of fprimepy's formats needs (a topology is 4 levels deep, a map
6); past them a file is refused, not read slowly or with a recursion error.
"""

from __future__ import annotations

import json
import os
import re
from typing import TYPE_CHECKING, Any

import yaml
from yaml.composer import Composer, ComposerError
from yaml.constructor import ConstructorError, SafeConstructor
from yaml.resolver import Resolver
from yaml.scanner import ScannerError

try:
    from yaml._yaml import CParser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    HAVE_LIBYAML = False
else:
    HAVE_LIBYAML = True

from fprimepy.errors import InputError, Location

__all__ = (
    "MAX_ALIAS_NODES",
    "MAX_DEPTH",
    "MAX_TEXT_BYTES",
    "YamlLoader",
    "compose_yaml",
    "decode_text",
    "load_json",
    "load_yaml",
    "read_json",
    "read_text",
    "yaml_error",
)

#: the largest text file read (64 MiB): a bigger one (or /dev/zero) is refused, not read
MAX_TEXT_BYTES = 64 << 20
#: the deepest nesting of YAML or JSON data
MAX_DEPTH = 100
#: the most nodes that the aliases of one YAML document may add by expanding
MAX_ALIAS_NODES = 100_000

# control characters (Unicode category Cc) but tab, line feed and carriage return
_CONTROL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")
_C0_NAMES = (
    *("NUL", "SOH", "STX", "ETX", "EOT", "ENQ", "ACK", "BEL", "BS", "HT", "LF", "VT", "FF", "CR"),
    *("SO", "SI", "DLE", "DC1", "DC2", "DC3", "DC4", "NAK", "SYN", "ETB", "CAN", "EM", "SUB"),
    *("ESC", "FS", "GS", "RS", "US"),
)


def _character_name(char: str) -> str:
    code = ord(char)
    if code < 0x20:
        return f"U+{code:04X} ({_C0_NAMES[code]})"
    if code == 0x7F:
        return "U+007F (DEL)"
    return f"U+{code:04X}"


def _line_at(text: str, index: int) -> tuple[int, int, str]:
    """The 1-based line and column of ``text[index]``, and that line."""
    start = text.rfind("\n", 0, index) + 1
    end = text.find("\n", index)
    line = text[start : end if end >= 0 else len(text)].rstrip("\r")
    return text.count("\n", 0, index) + 1, index - start + 1, line


def decode_text(data: bytes, file: str | None = None) -> str:
    """``data`` as text: strict UTF-8 without control characters but tab, LF and CR.

    Raises:
        InputError: at the line and column of the first byte that is not UTF-8, or of the first
            control character.
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        good = data[: exc.start].decode("utf-8").removeprefix("\ufeff")
        rest = data[exc.start :].split(b"\n", 1)[0].decode("utf-8", errors="replace")
        line, col, before = _line_at(good + rest, len(good))
        raise InputError(
            f"not UTF-8 text: byte {data[exc.start]:#04x} ({exc.reason}); save the file as UTF-8",
            Location(file, line, col),
            source_line=before,
        ) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    bad = _CONTROL.search(text)
    if bad is not None:
        line, col, source = _line_at(text, bad.start())
        raise InputError(
            f"control character {_character_name(bad.group())} in the text",
            Location(file, line, col),
            source_line=source,
        )
    return text


def read_text(
    path: str | os.PathLike[str], *, what: str = "file", limit: int = MAX_TEXT_BYTES
) -> str:
    """The text of the file ``path`` (see :func:`decode_text`), at most ``limit`` bytes of it.

    Raises:
        InputError: when it cannot be read (``cannot read the {what}: ...``), is larger than
            ``limit``, or is not text.
    """
    file = os.fspath(path)
    try:
        with open(file, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise InputError(f"cannot read the {what}: {exc.strerror or exc}", Location(file)) from None
    if len(data) > limit:
        raise InputError(f"the {what} is larger than {limit >> 20} MiB", Location(file))
    return decode_text(data, file)


# ---------------------------------------------------------------------------------------- YAML
class _Limits(Composer):
    """The composer's limits, shared by both loaders: every node gets its expanded size and
    depth (an alias counts as the whole node it names); composition stops with a
    :class:`yaml.MarkedYAMLError` at the first node past :data:`MAX_DEPTH` levels, at the alias
    that takes the expansion past :data:`MAX_ALIAS_NODES` nodes, or at an alias inside the node it
    names. The constructors then only ever see a tree of bounded size and depth."""

    if TYPE_CHECKING:  # the parser's, from the loader's other base

        def check_event(self, *choices: Any) -> bool: ...
        def peek_event(self) -> Any: ...

    def _start_limits(self) -> None:
        self._nesting = 0
        self._expanded: dict[int, tuple[int, int]] = {}  # id(node) -> (size, depth)
        self._alias_nodes = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            target = self.anchors.get(event.anchor)
            if target is not None:
                expanded = self._expanded.get(id(target))
                if expanded is None:
                    raise ComposerError(
                        None,
                        None,
                        f"alias *{event.anchor} is inside the node it names",
                        event.start_mark,
                    )
                self._alias_nodes += expanded[0]
                if self._alias_nodes > MAX_ALIAS_NODES:
                    raise ComposerError(
                        None,
                        None,
                        f"the aliases expand to more than {MAX_ALIAS_NODES} nodes",
                        event.start_mark,
                    )
            return Composer.compose_node(self, parent, index)
        self._nesting += 1
        try:
            if self._nesting > MAX_DEPTH:
                event = self.peek_event()
                raise ComposerError(
                    None,
                    None,
                    f"nested more than {MAX_DEPTH} levels deep",
                    event.start_mark if event is not None else None,
                )
            node = Composer.compose_node(self, parent, index)
        finally:
            self._nesting -= 1
        if node is not None:
            self._measure(node)
        return node

    def _measure(self, node: yaml.Node) -> None:
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        else:
            children = []
        size, depth = 1, 1
        for child in children:
            child_size, child_depth = self._expanded.get(id(child), (1, 1))
            size += child_size
            depth = max(depth, child_depth + 1)
        if depth > MAX_DEPTH:
            raise ComposerError(
                None,
                None,
                f"the aliases nest the data more than {MAX_DEPTH} levels deep",
                node.start_mark,
            )
        self._expanded[id(node)] = (size, depth)


class YamlLoader(_Limits, yaml.SafeLoader):
    """PyYAML's safe loader (pure Python) that refuses deep nesting, alias bombs and recursive
    aliases (:class:`_Limits`)."""

    def __init__(self, stream: str) -> None:
        yaml.SafeLoader.__init__(self, stream)
        self._start_limits()

    def fetch_flow_collection_start(self, TokenClass: Any) -> None:
        # the scanner looks ahead past every unclosed [ or { before the composer sees one: refuse
        # deep flow nesting here, in time linear in the text
        if self.flow_level >= MAX_DEPTH:
            raise ScannerError(
                None, None, f"nested more than {MAX_DEPTH} levels deep", self.get_mark()
            )
        super().fetch_flow_collection_start(TokenClass)


if HAVE_LIBYAML:

    class FastYamlLoader(_Limits, CParser, SafeConstructor, Resolver):
        """The same loader on libyaml's scanner and parser (C): the events come from C, the
        composition with its limits stays :class:`_Limits`'s. A 900-region map composes in
        0.2 s against 1.0 s."""

        def __init__(self, stream: str) -> None:
            CParser.__init__(self, stream)
            SafeConstructor.__init__(self)
            Resolver.__init__(self)
            Composer.__init__(self)
            self._start_limits()

        # Composer's Python composition, not CParser's own (which knows no limits)
        get_single_node = Composer.get_single_node
        compose_document = Composer.compose_document

        def compose_scalar_node(self, anchor: Any) -> yaml.ScalarNode:
            node = Composer.compose_scalar_node(self, anchor)
            if node.style == "":  # libyaml's plain style; PyYAML's is None
                node.style = None
            return node


def compose_yaml(text: str) -> tuple[Any, yaml.Node | None]:
    """The node tree of ``text`` and the loader that composed it (to construct values with).

    libyaml's parser when PyYAML has it; on any error ``text`` is read again by the pure-Python
    :class:`YamlLoader`, so that errors have one wording (and line and column) everywhere.

    Raises:
        yaml.YAMLError: if ``text`` is not YAML or exceeds the limits.
    """
    if HAVE_LIBYAML:
        fast = FastYamlLoader(text)
        try:
            return fast, fast.get_single_node()
        except yaml.YAMLError:
            pass
    loader = YamlLoader(text)
    return loader, loader.get_single_node()


def load_yaml(text: str) -> Any:
    """``text``'s data, composed by :func:`compose_yaml` (so within its limits).

    Raises:
        yaml.YAMLError: if ``text`` is not YAML or exceeds the limits.
    """
    loader, node = compose_yaml(text)
    return loader.construct_document(node) if node is not None else None


def _checked(construct: Any, what: str) -> Any:
    """A scalar constructor whose ValueError (``2026-13-45``, an int of 5,000 digits) is a
    :class:`yaml.MarkedYAMLError` at the scalar, not a traceback."""

    def constructor(loader: YamlLoader, node: yaml.ScalarNode) -> Any:
        try:
            return construct(loader, node)
        except (ValueError, OverflowError) as exc:
            raise ConstructorError(
                None, None, f"not a valid {what}: {exc}", node.start_mark
            ) from None

    return constructor


YamlLoader.add_constructor(
    "tag:yaml.org,2002:int", _checked(yaml.SafeLoader.construct_yaml_int, "integer")
)
YamlLoader.add_constructor(
    "tag:yaml.org,2002:timestamp", _checked(yaml.SafeLoader.construct_yaml_timestamp, "date")
)


if HAVE_LIBYAML:
    # the same constructors, the checked int and date ones included (registered just above)
    FastYamlLoader.yaml_constructors = YamlLoader.yaml_constructors


def yaml_error(
    exc: yaml.YAMLError, file: str, text: str, prefix: str = "not valid YAML"
) -> InputError:
    """A PyYAML error as an :class:`InputError` at its line and column in ``text``."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    problem = getattr(exc, "problem", None) or getattr(exc, "context", None) or str(exc)
    if mark is None:
        return InputError(f"{prefix}: {problem}", Location(file))
    lines = text.splitlines()
    line = lines[mark.line] if mark.line < len(lines) else None
    return InputError(
        f"{prefix}: {problem}", Location(file, mark.line + 1, mark.column + 1), source_line=line
    )


# ---------------------------------------------------------------------------------------- JSON
def _too_deep(value: Any) -> bool:
    """Whether ``value`` (parsed JSON) nests lists and objects more than :data:`MAX_DEPTH` deep."""
    stack: list[tuple[Any, int]] = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        children = item.values() if isinstance(item, dict) else item
        for child in children:
            if isinstance(child, dict | list):
                if depth + 1 > MAX_DEPTH:
                    return True
                stack.append((child, depth + 1))
    return False


def load_json(text: str, file: str | None = None) -> Any:
    """``text`` parsed as JSON, nested at most :data:`MAX_DEPTH` levels.

    Raises:
        InputError: at the line and column of a syntax error, or for nesting too deep.
    """
    try:
        value = json.loads(text)
    except json.JSONDecodeError as exc:
        lines = text.splitlines()
        line = lines[exc.lineno - 1] if 0 < exc.lineno <= len(lines) else None
        raise InputError(
            f"not valid JSON: {exc.msg}", Location(file, exc.lineno, exc.colno), source_line=line
        ) from None
    except RecursionError:
        value = None
        deep = True
    else:
        deep = isinstance(value, dict | list) and _too_deep(value)
    if deep:
        raise InputError(
            f"not valid JSON: nested more than {MAX_DEPTH} levels deep", Location(file)
        )
    return value


def read_json(path: str | os.PathLike[str], *, what: str = "file") -> Any:
    """The JSON in the file ``path`` (:func:`read_text`, then :func:`load_json`)."""
    return load_json(read_text(path, what=what), os.fspath(path))
