"""The one decoding layer (``fprimepy.reading``) and the shortened error lines (issue #14, item 5).

Text files: strict UTF-8 and no control characters, reported at ``file:line:col``. YAML and JSON:
nesting, alias expansion and recursive aliases refused while composing, before anything is built.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from fprimepy.errors import InputError, Location
from fprimepy.reading import (
    MAX_ALIAS_NODES,
    MAX_DEPTH,
    FastYamlLoader,
    YamlLoader,
    compose_yaml,
    decode_text,
    load_json,
    read_text,
)
from tests.hostile import BILLION_LAUGHS


def _error(data: bytes) -> InputError:
    with pytest.raises(InputError) as info:
        decode_text(data, "f.txt")
    return info.value


@pytest.mark.parametrize(
    ("data", "where", "what"),
    [
        (b"Env starts with false\nAlways post \xff\n", (2, 13), "byte 0xff"),
        (b"abc\n\xe2\x82", (2, 1), "byte 0xe2"),  # a character cut short at the end
        (b"caf\xc3\xa9 \xc0\xaf\n", (1, 6), "byte 0xc0"),  # the column counts characters
        (b"Always po\x00st\n", (1, 10), "U+0000 (NUL)"),
        (b"one\ntwo\nthr\x1bee\n", (3, 4), "U+001B (ESC)"),
        (b"\x7f\n", (1, 1), "U+007F (DEL)"),
        ("x\u0085y".encode(), (1, 2), "U+0085"),
        (b"a\x0cb", (1, 2), "U+000C (FF)"),
    ],
)
def test_bad_bytes_and_control_characters_are_reported_where_they_are(
    data: bytes, where: tuple[int, int], what: str
) -> None:
    error = _error(data)
    assert error.location == Location("f.txt", *where)
    assert what in error.message
    assert error.source_line is not None and "\x00" not in error.context()


def test_text_with_tabs_crlf_and_a_byte_order_mark_is_accepted() -> None:
    assert decode_text("\ufeffa\tb\r\nc\u00e9\n".encode()) == "a\tb\r\nc\u00e9\n"


def test_read_text_refuses_a_missing_file_a_folder_and_an_endless_one(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read the map"):
        read_text(tmp_path / "absent.yaml", what="map")
    with pytest.raises(InputError, match="cannot read the file"):
        read_text(tmp_path)
    with pytest.raises(InputError, match="larger than 1 MiB"):
        read_text("/dev/zero", limit=1 << 20)


ROOT = Path(__file__).resolve().parents[1]


def _load(text: str) -> object:
    loader = YamlLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def _load_fast(text: str) -> object:
    loader, node = compose_yaml(text)
    return loader.construct_document(node) if node is not None else None


Load = Callable[[str], object]


@pytest.fixture(params=[_load, _load_fast], ids=["python", "libyaml"])
def load(request: pytest.FixtureRequest) -> Load:
    """PyYAML's pure-Python loader, and :func:`compose_yaml` (libyaml's parser, falling back to the
    Python loader on an error): both refuse what is past the limits."""
    fn: Load = request.param
    return fn


def _tree(node: yaml.Node | None) -> object:
    """A node tree as plain data: tags, values, styles and the marks of every node."""
    if node is None:
        return None
    marks = (node.start_mark.line, node.start_mark.column, node.end_mark.line, node.end_mark.column)
    if isinstance(node, yaml.ScalarNode):
        return (node.tag, node.value, node.style, marks)
    if isinstance(node, yaml.SequenceNode):
        return (node.tag, node.flow_style, marks, [_tree(n) for n in node.value])
    assert isinstance(node, yaml.MappingNode)
    pairs = [(_tree(k), _tree(v)) for k, v in node.value]
    return (node.tag, node.flow_style, marks, pairs)


def test_the_libyaml_loader_composes_the_same_trees_as_the_python_one() -> None:
    files = sorted([*ROOT.glob("topologies/**/*.yaml"), *ROOT.glob("specs/**/*.yaml")], key=str)
    assert len(files) > 5
    texts = [f.read_text() for f in files] + [
        "a: |\n  one\n  two\nb: >\n  folded\nc: 'q'\nd: \"dq\"\ne: plain\nf: ~\n",
        "base: &b {x: 1}\none: *b\n",
        "- 1\n- 2.5\n- true\n- 2026-01-02\n- [a, {b: c}]\n",
    ]
    for text in texts:
        expected = YamlLoader(text).get_single_node()
        loader, node = compose_yaml(text)
        assert isinstance(loader, FastYamlLoader)
        assert _tree(node) == _tree(expected)


def test_an_error_has_the_python_loaders_wording_and_place() -> None:
    text = "a: 1\nb: [1, 2\nc: 3\n"
    with pytest.raises(yaml.MarkedYAMLError) as python:
        YamlLoader(text).get_single_node()
    with pytest.raises(yaml.MarkedYAMLError) as composed:
        compose_yaml(text)
    assert str(composed.value) == str(python.value)


def test_a_billion_laughs_is_refused_at_once(load: Load) -> None:
    start = time.process_time()
    with pytest.raises(yaml.MarkedYAMLError, match=f"more than {MAX_ALIAS_NODES} nodes") as info:
        load(BILLION_LAUGHS)
    assert time.process_time() - start < 2
    assert info.value.problem_mark is not None and info.value.problem_mark.line == 5


def test_a_few_aliases_still_work(load: Load) -> None:
    assert load("base: &b {x: 1}\none: *b\ntwo: [*b, *b]\n") == {
        "base": {"x": 1},
        "one": {"x": 1},
        "two": [{"x": 1}, {"x": 1}],
    }


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[" * 10_000, f"nested more than {MAX_DEPTH} levels deep"),
        ("a: " + "{b: " * 150 + "1" + "}" * 150, f"nested more than {MAX_DEPTH} levels deep"),
        # nesting built by aliases of nested lists
        (
            "a: &a " + "[" * 60 + "]" * 60 + "\nb: &b " + "[" * 50 + "*a" + "]" * 50 + "\n",
            f"nest the data more than {MAX_DEPTH} levels deep",
        ),
        ("a: &a [1, *a]\n", "alias *a is inside the node it names"),
        ("a: 2026-13-45\n", "not a valid date"),
        ("a: " + "9" * 5000 + "\n", "not a valid integer"),
    ],
)
def test_yaml_past_the_limits_is_an_error_with_its_place(
    text: str, message: str, load: Load
) -> None:
    with pytest.raises(yaml.MarkedYAMLError, match=re.escape(message)) as info:
        load(text)
    assert info.value.problem_mark is not None


def test_nesting_up_to_the_limit_loads(load: Load) -> None:
    depth = MAX_DEPTH
    assert load("[" * depth + "]" * depth) is not None


def test_json_nested_too_deeply_is_an_input_error() -> None:
    with pytest.raises(InputError, match=f"nested more than {MAX_DEPTH} levels deep"):
        load_json("[" * 100_000 + "]" * 100_000, "deep.json")
    with pytest.raises(InputError, match=f"nested more than {MAX_DEPTH} levels deep"):
        load_json("[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1), "deep.json")
    assert load_json("[" * MAX_DEPTH + "]" * MAX_DEPTH) is not None
    with pytest.raises(InputError, match="not valid JSON") as info:
        load_json('{"a":\n  tru}', "bad.json")
    assert info.value.location == Location("bad.json", 2, 3)


# ------------------------------------------------------------------------ shortened error lines


def test_a_long_line_is_shown_around_the_caret() -> None:
    line = "Always " + "post and " * 3000 + "nonexistent"
    col = line.index("nonexistent") + 1
    error = InputError(
        "unknown proposition 'nonexistent'", Location("s.txt", 2, col), source_line=line
    )
    text, shown, caret = error.context().splitlines()
    assert text == f"s.txt:2:{col}: unknown proposition 'nonexistent'"
    assert len(shown) <= 110 and shown.startswith("...") and shown.endswith("nonexistent")
    assert shown[caret.index("^") :].startswith("nonexistent")


def test_a_long_line_without_a_column_is_cut_and_short_lines_are_whole() -> None:
    error = InputError("bad", Location("f", 1), source_line="x" * 30_000)
    assert max(len(line) for line in error.context().splitlines()) <= 110
    short = InputError("bad", Location("f", 1, 3), source_line="a\tb\x00c")
    assert short.context().splitlines()[1:] == ["a b\ufffdc", "  ^"]


def test_a_long_message_is_cut_in_the_middle() -> None:
    error = InputError("unknown command '" + "x" * 30_000 + "'", Location("s.seq", 1, 4))
    assert len(error.context()) < 500
    assert error.context().startswith("s.seq:1:4: unknown command 'xxx")
