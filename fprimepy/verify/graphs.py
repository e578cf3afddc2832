"""An explicit strategy's transitions as arrays, for the liveness check.

The liveness check asks, once per system goal, for the strongly connected components of the
transitions that avoid the goal: a mission of 400 regions has 400 goals over some 50,000
transitions, and a component algorithm in Python (Tarjan's, iterative) spent 90 % of ``fprimepy
generate``'s time there. Here the transitions are two integer arrays; which of them satisfy a
formula is computed once per distinct valuation of the variables the formula reads (a goal reads a
few region bits, so a few dozen evaluations stand for 50,000 transitions); and the components come
from scipy's compiled implementation of Pearce's algorithm (D. J. Pearce, "A space-efficient
algorithm for finding strongly connected components", Inf. Process. Lett. 116(1), 2016).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy.sparse import csr_array
from scipy.sparse.csgraph import connected_components

from fprimepy.logic.types import StateId, VarName

__all__ = ("Mask", "Transitions", "strongly_connected_components")

Mask = npt.NDArray[np.bool_]
Labels = npt.NDArray[np.int32]
State = Mapping[VarName, bool]

#: codes of a valuation are built in int64: a formula reading more variables than this (current
#: and next together) is evaluated transition by transition instead
_MAX_CODE_BITS = 62


def strongly_connected_components(n: int, src: npt.ArrayLike, dst: npt.ArrayLike) -> Labels:
    """The component of each of the nodes ``0 .. n-1`` of the graph with edges ``src[k] ->
    dst[k]``: ``labels[u] == labels[v]`` exactly when ``u`` and ``v`` are on a common cycle (or
    equal)."""
    if n == 0:
        return np.zeros(0, dtype=np.int32)
    s = np.asarray(src, dtype=np.int32)
    d = np.asarray(dst, dtype=np.int32)
    graph = csr_array((np.ones(len(s), dtype=np.int8), (s, d)), shape=(n, n))
    _, labels = connected_components(graph, directed=True, connection="strong")
    return np.asarray(labels, dtype=np.int32)


@dataclass(frozen=True)
class Transitions:
    """The transitions ``states[src[k]] -> states[dst[k]]`` and every state's valuation as bits.

    ``bits[p, v]`` is the value of variable ``names[v]`` in ``states[p]``.
    """

    states: tuple[StateId, ...]
    src: npt.NDArray[np.int32]
    dst: npt.NDArray[np.int32]
    names: tuple[VarName, ...]
    bits: npt.NDArray[np.bool_]
    _distinct_cache: dict[
        tuple[tuple[VarName, ...], tuple[VarName, ...]],
        tuple[npt.NDArray[np.int64], npt.NDArray[np.intp]],
    ] = field(default_factory=dict, init=False, repr=False, compare=False)

    @staticmethod
    def of(
        states: Sequence[StateId],
        edges: Sequence[tuple[StateId, StateId]],
        values: Mapping[StateId, State],
        names: Sequence[VarName],
    ) -> Transitions:
        position = {s: p for p, s in enumerate(states)}
        src = np.fromiter((position[s] for s, _ in edges), dtype=np.int32, count=len(edges))
        dst = np.fromiter((position[t] for _, t in edges), dtype=np.int32, count=len(edges))
        bits = np.array([[values[s][v] for v in names] for s in states], dtype=np.bool_).reshape(
            len(states), len(names)
        )
        return Transitions(tuple(states), src, dst, tuple(names), bits)

    def _codes(self, variables: Sequence[VarName]) -> npt.NDArray[np.int64]:
        """Each state's valuation of ``variables`` as an integer (bit ``k`` is ``variables[k]``)."""
        column = {v: k for k, v in enumerate(self.names)}
        weights = np.left_shift(np.int64(1), np.arange(len(variables), dtype=np.int64))
        chosen = self.bits[:, [column[v] for v in variables]].astype(np.int64)
        return np.asarray(chosen @ weights, dtype=np.int64)

    def _distinct(
        self, cur: tuple[VarName, ...], nx: tuple[VarName, ...]
    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.intp]]:
        """The distinct codes of ``cur`` (state left) and ``nx`` (state entered) over the
        transitions, and each transition's index among them: made once per pair of variable
        lists (the 400 goals "visit r" of a grid mission all read the same region bits)."""
        key = (cur, nx)
        found = self._distinct_cache.get(key)
        if found is None:
            codes = (self._codes(cur)[self.src] << len(nx)) | self._codes(nx)[self.dst]
            distinct, inverse = np.unique(codes, return_inverse=True)
            found = self._distinct_cache[key] = (distinct, inverse.reshape(-1))
        return found

    def satisfying(
        self,
        holds: Callable[[State, State], bool],
        current: Sequence[VarName],
        nxt: Sequence[VarName],
    ) -> Mask:
        """Which transitions satisfy ``holds(cur, nxt)``, a formula reading the variables
        ``current`` of the state it leaves and ``nxt`` of the state it enters.

        The formula is evaluated once per distinct valuation of those variables that occurs.
        """
        cur, nx = sorted(current), sorted(nxt)
        if len(cur) + len(nx) > _MAX_CODE_BITS:
            rows = self.bits
            names = self.names

            def state(p: int) -> dict[VarName, bool]:
                return dict(zip(names, rows[p].tolist(), strict=True))

            return np.fromiter(
                (holds(state(s), state(t)) for s, t in zip(self.src, self.dst, strict=True)),
                dtype=np.bool_,
                count=len(self.src),
            )
        distinct, inverse = self._distinct(tuple(cur), tuple(nx))
        results = np.empty(len(distinct), dtype=np.bool_)
        for k, code in enumerate(distinct.tolist()):
            now = {v: bool((code >> (len(nx) + b)) & 1) for b, v in enumerate(cur)}
            then = {v: bool((code >> b) & 1) for b, v in enumerate(nx)}
            results[k] = holds(now, then)
        return np.asarray(results[inverse], dtype=np.bool_)

    def fair_components(self, avoiding: Mask, marks: Sequence[Mask]) -> list[tuple[StateId, ...]]:
        """The components of the transitions ``avoiding`` that hold a cycle on which every mark
        occurs (each a set of transitions: the environment's goals), as sorted state ids, in the
        order of their smallest state."""
        src, dst = self.src[avoiding], self.dst[avoiding]
        labels = strongly_connected_components(len(self.states), src, dst)
        inner = labels[src] == labels[dst]
        if not inner.any():
            return []
        fair = set(np.unique(labels[src[inner]]).tolist())
        for mark in marks:
            marked = inner & mark[avoiding]
            fair &= set(np.unique(labels[src[marked]]).tolist())
            if not fair:
                return []
        found = []
        ids = np.asarray(self.states)
        for label in fair:
            found.append(tuple(sorted(ids[labels == label].tolist())))
        return sorted(found)
