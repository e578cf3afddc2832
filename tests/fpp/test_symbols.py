"""FPP module paths and names of Python classes: package that exports them, unique, framework."""

from __future__ import annotations

import enum

import pytest

from fprimepy.components.demo import SignalGen, SignalType
from fprimepy.core.fw import CmdResponse, Log, Sched
from fprimepy.errors import InputError
from fprimepy.fpp.symbols import Symbols, module_path
from tests.fpp.sample_components import Reading


def test_a_class_its_package_exports_lives_in_the_package_module() -> None:
    assert SignalGen.__module__ == "fprimepy.components.demo.signal_gen"
    assert module_path(SignalGen) == ("fprimepy", "components", "demo")


def test_a_class_its_package_does_not_export_keeps_its_module_path() -> None:
    assert module_path(Reading) == ("tests", "fpp", "sample_components")


def test_framework_classes_have_their_f_prime_names() -> None:
    symbols = Symbols()
    assert symbols.name(CmdResponse, "enum") == ("Fw", "CmdResponse")
    assert symbols.name(Log, "port type") == ("Fw", "Log")
    assert symbols.name(Sched, "port type") == ("Svc", "Sched")
    assert symbols.enum(CmdResponse) == "Fw.CmdResponse"
    assert symbols.enums == {}
    assert symbols.enum(SignalType) == "fprimepy.components.demo.SignalType"


def test_two_classes_with_one_fpp_name_are_refused() -> None:
    first = enum.IntEnum("first", {"A": 0})
    second = enum.IntEnum("second", {"B": 0})
    for cls in (first, second):
        cls.__name__, cls.__module__ = "Twin", "somewhere"
    symbols = Symbols()
    symbols.enum(first)
    with pytest.raises(InputError, match=r"would both be FPP somewhere\.Twin"):
        symbols.enum(second)
