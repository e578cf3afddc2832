"""Python annotations as FPP types and Python values as FPP literals."""

from __future__ import annotations

import enum
from typing import Any

import pytest

from fprimepy import F32, F64, I8, U16, U32, CmdResponse, Severity, String
from fprimepy.fpp.symbols import Symbols
from fprimepy.fpp.types import enum_definition, fpp_type, literal


class Mode(enum.IntEnum):
    """Operating mode."""

    OFF = 0
    on = 1


@pytest.mark.parametrize(
    ("annotation", "expected"),
    [
        (U32, "U32"),
        (I8, "I8"),
        (F32, "F32"),
        (float, "F64"),
        (int, "I64"),
        (bool, "bool"),
        (String[40], "string size 40"),
        (str, "string size 80"),
        (CmdResponse, "Fw.CmdResponse"),
        (Severity, "Fw.LogSeverity"),
    ],
)
def test_annotations_map_to_fpp_types(annotation: Any, expected: str) -> None:
    assert fpp_type(annotation, Symbols()) == expected


def test_a_user_enum_is_named_by_its_module_and_recorded_for_export() -> None:
    symbols = Symbols()
    assert fpp_type(Mode, symbols) == "tests.fpp.test_types.Mode"
    assert symbols.enums == {Mode: ("tests", "fpp", "test_types", "Mode")}
    assert enum_definition(Mode, "Mode", "") == [
        "@ Operating mode.",
        "enum Mode { OFF = 0, $on = 1 }",
    ]


def test_a_python_only_type_has_no_fpp_type() -> None:
    with pytest.raises(TypeError, match="not an F Prime serializable type"):
        fpp_type(list[int], Symbols())


@pytest.mark.parametrize(
    ("annotation", "value", "expected"),
    [
        (U16, 7, "7"),
        (U16, 7.0, "7"),
        (F32, 0.5, "0.5"),
        (F64, 3, "3.0"),
        (bool, True, "true"),
        (String[10], 'a"b', '"a\\"b"'),
        (Mode, 1, "tests.fpp.test_types.Mode.$on"),
        (Mode, "OFF", "tests.fpp.test_types.Mode.OFF"),
    ],
)
def test_values_become_fpp_literals(annotation: Any, value: Any, expected: str) -> None:
    assert literal(annotation, value, Symbols()) == expected


@pytest.mark.parametrize(
    ("annotation", "value"), [(F32, float("inf")), (U32, 1.5), (Mode, 9), (U32, "x")]
)
def test_values_fpp_cannot_write_give_no_literal(annotation: Any, value: Any) -> None:
    assert literal(annotation, value, Symbols()) is None
