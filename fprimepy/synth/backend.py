"""The BDD library behind the solver: ``dd.cudd`` (CUDD, C) when importable, else ``dd.autoref``.

Both offer the same ``BDD`` / ``Function`` API; the fused CUDD operators (``and_exists``,
``or_forall``, ``Cudd_bddSwapVariables``) are used when present and replaced by their two-step
equivalents otherwise. Measured on the corpus (``reference/synthesis.md`` §6): CUDD is 7-200x
faster.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import ModuleType
from typing import Any, Literal, TypeAlias

from fprimepy.errors import InputError

__all__ = ("BACKENDS", "Backend", "BackendName", "Bdd", "Node", "open_backend")

BackendName: TypeAlias = Literal["cudd", "autoref"]
BACKENDS: tuple[BackendName, ...] = ("cudd", "autoref")

Bdd: TypeAlias = Any
"""A ``dd`` BDD manager (``dd.cudd.BDD`` or ``dd.autoref.BDD``; dd ships no type stubs)."""

Node: TypeAlias = Any
"""A ``dd`` BDD node (``Function``)."""


def _module(name: BackendName) -> ModuleType | None:
    try:
        return importlib.import_module(f"dd.{name}")
    except ImportError:
        return None


@dataclass(frozen=True)
class Backend:
    """An open BDD manager and the fused operators its library offers."""

    name: BackendName
    bdd: Bdd
    module: ModuleType

    def and_exists(self, u: Node, v: Node, qvars: Iterable[str]) -> Node:
        """``\\E qvars . u & v`` (CUDD: one relational-product call)."""
        if self.name == "cudd":
            return self.module.and_exists(u, v, qvars)
        return self.bdd.exist(qvars, u & v)

    def or_forall(self, u: Node, v: Node, qvars: Iterable[str]) -> Node:
        """``\\A qvars . u | v``."""
        if self.name == "cudd":
            return self.module.or_forall(u, v, qvars)
        return self.bdd.forall(qvars, u | v)

    def swap(self, u: Node, pairs: Mapping[str, str]) -> Node:
        """``u`` with each variable of ``pairs`` exchanged with its partner (priming/unpriming)."""
        if self.name == "cudd":
            return self.bdd._swap(u, pairs)
        both = dict(pairs)
        both.update({v: k for k, v in pairs.items()})
        return self.bdd.let(both, u)

    def set_reordering(self, on: bool) -> None:
        self.bdd.configure(reordering=on)

    def node_count(self) -> int:
        """Live nodes in the manager (a memory gauge for the progress display)."""
        return len(self.bdd)


def open_backend(name: str | None = None, *, reorder: bool = True) -> Backend:
    """A fresh BDD manager: ``name`` ("cudd" or "autoref") or the fastest importable one.

    Raises:
        InputError: if ``name`` is unknown or its library cannot be imported.
    """
    if name is None:
        for candidate in BACKENDS:
            module = _module(candidate)
            if module is not None:
                return _open(candidate, module, reorder)
        raise InputError("no BDD library: install dd")  # pragma: no cover - dd is a dependency
    if name not in BACKENDS:
        raise InputError(f"unknown BDD backend {name!r}; choose one of {', '.join(BACKENDS)}")
    backend_name: BackendName = "cudd" if name == "cudd" else "autoref"
    module = _module(backend_name)
    if module is None:
        raise InputError(f"BDD backend {name!r} is not available (dd.{name} cannot be imported)")
    return _open(backend_name, module, reorder)


def _open(name: BackendName, module: ModuleType, reorder: bool) -> Backend:
    bdd = module.BDD()
    # dd.autoref's sifting runs in Python and costs more than it saves on the corpus: CUDD only.
    bdd.configure(reordering=reorder and name == "cudd")
    return Backend(name=name, bdd=bdd, module=module)
