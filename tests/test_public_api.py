"""Every public module has a tuple ``__all__`` whose names exist (anyio's guard of the façade)."""

from __future__ import annotations

import importlib
import pkgutil

import pytest

import fprimepy

MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(fprimepy.__path__, "fprimepy.")
    if not any(part.startswith("_") for part in m.name.split("."))
    and not m.name.startswith("fprimepy.cli.")
)


@pytest.mark.parametrize("name", MODULES)
def test_public_module_has_a_tuple_all_of_existing_names(name: str) -> None:
    module = importlib.import_module(name)
    exported = getattr(module, "__all__", None)
    if exported is None:
        pytest.fail(f"module {name} has no __all__")
    if not isinstance(exported, tuple):
        pytest.fail(f"{name}.__all__ is not a tuple")
    missing = [n for n in exported if not hasattr(module, n)]
    assert missing == [], f"{name}.__all__ names what it does not define: {missing}"
