"""Fuzzing the structured-English front end: any bytes, any words, any nesting compile or raise an
InputError that names its line, never another exception, never a hang."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from fprimepy.errors import InputError
from fprimepy.spec.parser import keywords
from tests.fuzz.budget import bounded, fuzz
from tests.spec.speckit import compile_text

PIECES = (
    *("person", "fire", "radio", "pick_up", "carrying", "r1", "r2", "r3", "rooms", "g1", "g2"),
    *("all rooms", "any rooms", "each rooms", "the corresponding rooms", "Group rooms is r1, r2"),
    *("Group g1 is g2", "Group g2 is g1", "not", "and", "or", "(", ")", "!", "&", "|", "->"),
    *("<->", "start of", "end of", "near r1", "between r1 and r2", "within 10 of r2"),
    *("stay there", "visit", "do", "always", "you are in", "you were sensing", "iff", "true"),
    *("after each time", "is set on", "and reset on", "is toggled on", "if", "then", "unless"),
    *(",", ".", ";", "#", "\t", "Env starts with false", "Robot starts in r1 with false"),
)
WORDS = st.sampled_from(sorted(keywords()) + list(PIECES))
SENTENCE = st.lists(WORDS, max_size=12).map(" ".join)
TEXT = st.lists(SENTENCE, min_size=1, max_size=6).map("\n".join)


def _compiles_or_input_error(text: str) -> None:
    error: InputError | None = None
    with bounded(20):
        try:
            compile_text(text)
        except InputError as exc:
            error = exc
    if error is not None:
        assert error.location is not None and error.location.line is not None, error
        assert len(error.context()) < 1000


@fuzz
@given(TEXT)
def test_word_salad_compiles_or_is_an_input_error(text: str) -> None:
    _compiles_or_input_error(text)


@fuzz
@given(st.text(max_size=200))
def test_any_text_compiles_or_is_an_input_error(text: str) -> None:
    _compiles_or_input_error(text)


@settings(fuzz, max_examples=60)  # a sentence 100 deep takes a while to compile: fewer of them
@given(
    st.sampled_from(["not ", "! ", "(", "not (", "r1 and (", "r1 or (r2 and ("]),
    st.integers(min_value=0, max_value=300),
    st.sampled_from(
        ["Always ", "Visit ", "If you are sensing person then always ", "Do radio if "]
    ),
)
def test_any_nesting_compiles_or_is_an_input_error(opening: str, depth: int, head: str) -> None:
    closing = ")" * (opening.count("(") * depth)
    _compiles_or_input_error(head + opening * depth + "r1" + closing)


@fuzz
@given(st.binary(max_size=200))
def test_any_bytes_decode_and_compile_or_are_an_input_error(data: bytes) -> None:
    from fprimepy.reading import decode_text

    try:
        text = decode_text(data, "spec.txt")
    except InputError as exc:
        error = exc
    else:
        _compiles_or_input_error(text)
        return
    assert error.location is not None and error.location.line is not None
