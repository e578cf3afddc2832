"""Fuzzing the topology loader: any bytes, any YAML, any mutation of the reference topology load or
raise an InputError, never another exception, never a hang.

The loader imports the modules a topology names; here it may import only fprimepy's own (a
generated ``class: antigravity.X`` must not open a browser), anything else is an ImportError as
for a module that does not exist.
"""

from __future__ import annotations

import importlib
import tempfile
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from fprimepy.errors import InputError
from fprimepy.topology import build, load_topology
from tests.fuzz.budget import bounded, fuzz
from tests.gds.gdskit import REF

REF_TEXT = REF.read_text(encoding="utf-8")
CLASSES = (
    "fprimepy.components.svc.CommandDispatcher",
    "fprimepy.components.demo.Counter",
    "fprimepy.components.svc.Nope",
    "fprimepy.nope.X",
    "..x",
    "x",
    "a.b",
    "",
)


class _OwnModulesOnly:
    """``importlib`` for the loader, importing only fprimepy's modules."""

    def import_module(self, name: str, package: str | None = None) -> ModuleType:
        if not name.startswith("fprimepy."):
            raise ModuleNotFoundError(f"No module named {name!r}")
        return importlib.import_module(name, package)


@pytest.fixture(scope="module")
def folder() -> Iterator[Path]:
    with tempfile.TemporaryDirectory() as name:
        yield Path(name)


@pytest.fixture(scope="module", autouse=True)
def own_modules_only() -> Iterator[None]:
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(build, "importlib", _OwnModulesOnly())
        yield


def _loads_or_input_error(folder: Path, data: bytes) -> None:
    path = folder / "top.yaml"
    path.write_bytes(data)
    error: InputError | None = None
    with bounded(20):
        try:
            load_topology(path)
        except InputError as exc:
            error = exc
    if error is not None:
        assert error.location is not None and error.location.file == str(path), error
        assert len(error.context()) < 1000


SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(),
    st.text(max_size=20),
    st.sampled_from(CLASSES),
)
DATA = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.dictionaries(
            st.sampled_from(
                ["topology", "instances", "connections", "patterns", "class", "base_id"]
            )
            | st.text(max_size=8),
            inner,
            max_size=4,
        )
    ),
    max_leaves=20,
)


@fuzz
@given(DATA)
def test_any_yaml_data_loads_or_is_an_input_error(folder: Path, data: Any) -> None:
    _loads_or_input_error(folder, yaml.safe_dump(data, allow_unicode=True).encode())


@fuzz
@given(
    st.integers(min_value=0, max_value=len(REF_TEXT)),
    st.integers(min_value=0, max_value=40),
    st.text(alphabet=st.sampled_from([*"[]{}:,&*!?|>-'\"#\n \t0x1fFeE.9", "\x00", "é"])),
)
def test_any_edit_of_the_reference_loads_or_is_an_input_error(
    folder: Path, at: int, cut: int, insert: str
) -> None:
    text = REF_TEXT[:at] + insert + REF_TEXT[at + cut :]
    _loads_or_input_error(folder, text.encode())


@fuzz
@given(st.binary(max_size=300))
def test_any_bytes_load_or_are_an_input_error(folder: Path, data: bytes) -> None:
    _loads_or_input_error(folder, data)


@fuzz
@given(st.sampled_from(["[", "{a: ", "- ", "&a [*a, "]), st.integers(min_value=1, max_value=3000))
def test_any_nesting_loads_or_is_an_input_error(folder: Path, opening: str, depth: int) -> None:
    _loads_or_input_error(folder, (opening * depth).encode())
