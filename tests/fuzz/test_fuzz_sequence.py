"""Fuzzing command sequences: any text, any time, any arguments parse into F Prime times and
encoded commands or raise an InputError at ``line:col``, never another exception, never a hang."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fprimepy.errors import InputError
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.sequence import parse_sequence
from fprimepy.topology import load_topology
from tests.fuzz.budget import bounded, fuzz
from tests.gds.gdskit import REF

DICTIONARY = Dictionary.from_topology(load_topology(REF))
MAX_SECONDS = 2**32 - 1  # F Prime's times are U32 seconds
COMMANDS = sorted(DICTIONARY.commands)

DIGITS = st.text(alphabet="0123456789", min_size=1, max_size=12) | st.integers(0, 6000).map(
    lambda n: "9" * n
)
TIMES = st.one_of(
    st.builds(lambda s: f"R{s}", DIGITS),
    st.builds(lambda h, m, s: f"R{h}:{m}:{s}", DIGITS, DIGITS, DIGITS),
    st.builds(lambda s, f: f"R{s}.{f}", DIGITS, DIGITS),
    st.builds(
        lambda y, d, h, m, s: f"{y}-{d}T{h}:{m}:{s}",
        st.integers(0, 9999).map("{:04d}".format),
        st.integers(0, 999).map("{:03d}".format),
        st.integers(0, 99).map("{:02d}".format),
        st.integers(0, 99).map("{:02d}".format),
        st.sampled_from(["00", "59", "60", "60.9", "61", "00.", "59.999999"]),
    ),
    st.builds(
        lambda y, mo, d, z: f"{y}-{mo}-{d}T12:00:00{z}",
        st.integers(0, 9999).map("{:04d}".format),
        st.integers(0, 13).map("{:02d}".format),
        st.integers(0, 32).map("{:02d}".format),
        st.sampled_from(["", "Z", "+23:59", "-23:59", "+99:00"]),
    ),
    st.text(max_size=12),
)
ARGUMENTS = st.lists(
    st.one_of(
        st.integers(-(2**70), 2**70).map(str),
        st.floats().map(repr),
        st.text(max_size=10).map(lambda t: '"' + t.replace('"', "") + '"'),
        st.sampled_from(["SQUARE", "nan", "inf", "-0", "0x10", "true", '"', ",", ";", "#"]),
    ),
    max_size=4,
).map(", ".join)
LINES = st.builds(
    lambda t, c, a: f"{t} {c} {a}",
    TIMES,
    st.sampled_from(COMMANDS) | st.text(max_size=10),
    ARGUMENTS,
)


def _parses_or_input_error(text: str) -> None:
    error: InputError | None = None
    with bounded(20):
        try:
            sequence = parse_sequence(text, DICTIONARY, "s.seq")
        except InputError as exc:
            error = exc
    if error is not None:
        assert error.location is not None and error.location.line is not None, error
        assert error.location.col is not None, error
        assert len(error.context()) < 1000
        return
    for step in sequence.steps:
        assert 0 <= step.time <= MAX_SECONDS
        assert step.when  # an absolute time can be printed


@fuzz
@given(st.lists(LINES, min_size=1, max_size=4).map("\n".join))
def test_any_sequence_line_parses_or_is_an_input_error(text: str) -> None:
    _parses_or_input_error(text)


@fuzz
@given(st.binary(max_size=200))
def test_any_bytes_parse_or_are_an_input_error(data: bytes) -> None:
    from fprimepy.reading import decode_text

    try:
        text = decode_text(data, "s.seq")
    except InputError:
        return
    _parses_or_input_error(text)


@pytest.mark.parametrize("time_text", ["R" + "9" * 400, "R" + "9" * 5000, "0000-001T00:00:00"])
def test_the_issues_times_are_input_errors(time_text: str) -> None:
    with pytest.raises(InputError, match="out of range"):
        parse_sequence(f"{time_text} cmdDisp.CMD_NO_OP\n", DICTIONARY)
