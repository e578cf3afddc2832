"""Topologies and sequences that used to end in a traceback, or were accepted out of range: each is
now an InputError at its place (issue #14, items 5 and 6)."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.errors import InputError, Location
from fprimepy.gds.dictionary import Dictionary
from fprimepy.gds.sequence import parse_sequence
from fprimepy.topology import load_topology
from tests.gds.gdskit import REF
from tests.hostile import BILLION_LAUGHS

REF_TEXT = REF.read_text(encoding="utf-8")


def _write(tmp_path: Path, data: str | bytes) -> Path:
    path = tmp_path / "top.yaml"
    if isinstance(data, str):
        path.write_text(data, encoding="utf-8")
    else:
        path.write_bytes(data)
    return path


def _error(path: Path) -> InputError:
    with pytest.raises(InputError) as info:
        load_topology(path)
    return info.value


def _line_of(text: str, needle: str) -> int:
    return next(n for n, line in enumerate(text.splitlines(), 1) if needle in line)


@pytest.mark.parametrize(
    ("bad", "message"),
    [(b"R\xffef", "not UTF-8 text: byte 0xff"), (b"R\x00ef", "control character U+0000 (NUL)")],
)
def test_bad_bytes_are_positioned(tmp_path: Path, bad: bytes, message: str) -> None:
    path = _write(tmp_path, REF_TEXT.encode().replace(b"Ref", bad, 1))
    error = _error(path)
    assert message in error.message
    assert error.location == Location(str(path), _line_of(REF_TEXT, "topology: Ref"), 12)


def test_ten_thousand_brackets_are_refused(tmp_path: Path) -> None:
    error = _error(_write(tmp_path, "[" * 10_000 + "\n"))
    assert "nested more than 100 levels deep" in error.message
    assert error.location is not None and error.location.line == 1


def test_a_billion_laughs_in_init_is_refused_at_once(tmp_path: Path) -> None:
    laughs = BILLION_LAUGHS.replace("\n", ", ").rstrip(", ")  # as a flow mapping
    text = REF_TEXT.replace("init: {milestone: 1}", "init: {milestone: 1, " + laughs + "}")
    start = time.process_time()
    error = _error(_write(tmp_path, text))
    assert time.process_time() - start < 5
    assert "aliases expand to more than 100000 nodes" in error.message


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("? [a, b]\n: 1\n", (1, 3), "a key must be a single value, not a list or a mapping"),
        (
            "topology: T\ninstances: {a: {class: x, base_id: 2026-13-45}}\n",
            (2, 36),
            "not a valid date",
        ),
    ],
)
def test_keys_and_values_yaml_cannot_build_are_input_errors(
    tmp_path: Path, text: str, where: tuple[int, int], message: str
) -> None:
    path = _write(tmp_path, text)
    error = _error(path)
    assert message in error.message
    assert error.location == Location(str(path), *where)


@pytest.mark.parametrize("dotted", ["..x", "fprimepy..svc.X", ".svc.CommandDispatcher", "a.b c"])
def test_a_class_that_is_no_dotted_path_is_refused(tmp_path: Path, dotted: str) -> None:
    path = _write(tmp_path, REF_TEXT.replace("fprimepy.components.svc.CommandDispatcher", dotted))
    error = _error(path)
    assert "must be a dotted path of names" in error.message
    assert error.location is not None and error.location.line == _line_of(REF_TEXT, "cmdDisp:")


def test_a_base_id_past_u32_is_refused_by_check_dict_and_fpp_export(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, REF_TEXT.replace("base_id: 0x1200", "base_id: 0x100000000"))
    error = _error(path)
    assert "at most 0xffffffff: F Prime's ids are U32" in error.message
    assert error.location is not None and error.location.line == _line_of(REF_TEXT, "0x1200")
    assert main(["check", str(path)]) == 2
    assert main(["dict", str(path), "-o", str(tmp_path / "dict.json")]) == 2
    assert main(["fpp", "export", str(path), "-o", str(tmp_path / "fpp")]) == 2
    assert capsys.readouterr().err.count("F Prime's ids are U32") == 3
    assert not (tmp_path / "dict.json").exists()


def test_ids_that_run_past_u32_from_a_base_id_are_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, REF_TEXT.replace("base_id: 0x1200", "base_id: 0xffffffff"))
    error = _error(path)
    assert "ids 0xffffffff..0x100000001 do not fit in F Prime's U32 ids" in error.message


def test_a_port_index_of_5000_digits_is_refused(tmp_path: Path) -> None:
    text = REF_TEXT.replace("cycleOut[0]", "cycleOut[" + "9" * 5000 + "]")
    error = _error(_write(tmp_path, text))
    assert "is not of the form" in error.message and len(error.message) < 300


# ------------------------------------------------------------------------------------ sequences


@pytest.fixture(scope="module")
def ref_dict() -> Dictionary:
    return Dictionary.from_topology(load_topology(REF))


@pytest.mark.parametrize(
    ("time_text", "message"),
    [
        ("R" + "9" * 5000, "a relative time is at most 4294967295 s"),
        ("R" + "9" * 400, "a relative time is at most 4294967295 s"),  # was an endless wait
        ("R" + "9" * 5000 + ":00:00", "a relative time is at most 4294967295 s"),
        ("R4294967296", "a relative time is at most 4294967295 s"),
        ("R1193047:00:00", "a relative time is at most 4294967295 s"),
        ("0000-001T00:00:00", "an absolute time is from 1970-001T00:00:00"),
        ("1969-365T23:59:59", "an absolute time is from 1970-001T00:00:00"),
        ("2106-038T06:28:16", "an absolute time is from 1970-001T00:00:00"),
        ("9999-12-31T23:59:59-23:59", "an absolute time is from 1970-001T00:00:00"),
        ("9999-366T23:59:60.9", "bad time '9999-366T23:59:60.9'"),  # 9999 is no leap year
        ("2023-366T00:00:00", "bad time '2023-366T00:00:00'"),
    ],
)
def test_times_that_are_no_f_prime_time_are_refused(
    ref_dict: Dictionary, time_text: str, message: str
) -> None:
    with pytest.raises(InputError) as info:
        parse_sequence(f"R1 cmdDisp.CMD_NO_OP\n{time_text} cmdDisp.CMD_NO_OP\n", ref_dict, "s.seq")
    assert info.value.location == Location("s.seq", 2, 1)
    assert message in info.value.message
    assert len(info.value.message) < 200


@pytest.mark.parametrize(
    ("time_text", "seconds"),
    [
        ("R4294967295", 4294967295.0),
        ("1970-001T00:00:00", 0.0),
        ("2106-038T06:28:15", 4294967295.0),
        ("2024-366T00:00:00", 1735603200.0),
        ("R00:00:01." + "5" * 5000, 1.5555555555555556),
    ],
)
def test_times_at_the_ends_of_the_range_are_read(
    ref_dict: Dictionary, time_text: str, seconds: float
) -> None:
    [step] = parse_sequence(f"{time_text} cmdDisp.CMD_NO_OP\n", ref_dict).steps
    assert step.time == seconds


def test_a_line_of_only_a_comma_is_an_input_error(ref_dict: Dictionary) -> None:
    with pytest.raises(InputError, match="a line is a time, a command and its arguments") as info:
        parse_sequence("R1 cmdDisp.CMD_NO_OP\n , \n", ref_dict, "s.seq")  # found by tests/fuzz
    assert info.value.location == Location("s.seq", 2, 1)


@pytest.mark.parametrize(
    ("data", "where"),
    [(b"R1 cmdDisp.CMD_NO_OP\nR1 cmdDisp.CMD_\xffNO_OP\n", (2, 16)), (b"R1\x00 x\n", (1, 3))],
)
def test_bad_bytes_in_a_sequence_file_are_positioned(
    tmp_path: Path, data: bytes, where: tuple[int, int]
) -> None:
    path = tmp_path / "s.seq"
    path.write_bytes(data)
    assert main(["seq", "check", str(path), str(REF)]) == 2
    from fprimepy.gds.sequence import load_sequence

    with pytest.raises(InputError) as info:
        load_sequence(path, Dictionary.from_topology(load_topology(REF)))
    assert info.value.location == Location(str(path), *where)
