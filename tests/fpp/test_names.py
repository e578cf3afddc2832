"""FPP identifiers and literals: reserved words escaped, strings quoted, bad names refused."""

from __future__ import annotations

import pytest

from fprimepy.errors import InputError
from fprimepy.fpp.names import annotation, ident, qualified, string_literal


@pytest.mark.parametrize("word", ["type", "time", "size", "id", "on", "event", "port", "U32"])
def test_reserved_words_are_escaped_with_a_dollar(word: str) -> None:
    assert ident(word) == f"${word}"


def test_ordinary_names_are_left_alone() -> None:
    assert ident("value") == "value"
    assert ident("Opcode") == "Opcode"
    assert qualified(("components", "state", "X")) == "components.$state.X"


def test_a_name_fpp_cannot_write_is_an_input_error() -> None:
    with pytest.raises(InputError, match="argument 'hé' is not an FPP identifier"):
        ident("hé", "argument")


def test_string_literals_escape_quotes_and_backslashes_and_flatten_newlines() -> None:
    assert string_literal('say "hi" \\o/') == '"say \\"hi\\" \\\\o/"'
    assert string_literal("two\nlines") == '"two lines"'


def test_annotations_are_one_line_each_and_nothing_for_empty_text() -> None:
    assert annotation("first\nsecond", "  ") == ["  @ first", "  @ second"]
    assert annotation("   ") == []
