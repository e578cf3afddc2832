"""The verifier's transition arrays: components agree with networkx's, formulas are evaluated per
distinct valuation exactly as per transition, and fair components are the ones a direct search
finds."""

from __future__ import annotations

import random
from collections.abc import Mapping

import networkx as nx
import numpy as np
import pytest

from fprimepy.verify.graphs import Transitions, strongly_connected_components


def _as_sets(labels: np.ndarray) -> set[frozenset[int]]:
    groups: dict[int, set[int]] = {}
    for node, label in enumerate(labels.tolist()):
        groups.setdefault(label, set()).add(node)
    return {frozenset(g) for g in groups.values()}


def _random_graph(seed: int) -> tuple[int, list[tuple[int, int]]]:
    rng = random.Random(seed)
    n = rng.randint(1, 60)
    return n, [(rng.randrange(n), rng.randrange(n)) for _ in range(rng.randint(0, 3 * n))]


@pytest.mark.parametrize("seed", range(40))
def test_components_are_networkx_components_on_random_graphs(seed: int) -> None:
    n, edges = _random_graph(seed)
    graph = nx.DiGraph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from(edges)
    labels = strongly_connected_components(n, [s for s, _ in edges], [t for _, t in edges])
    assert _as_sets(labels) == {frozenset(c) for c in nx.strongly_connected_components(graph)}


def test_a_cycle_through_100000_nodes_is_one_component() -> None:
    n = 100_000
    src = np.arange(n)
    assert len(set(strongly_connected_components(n, src, (src + 1) % n).tolist())) == 1
    assert len(set(strongly_connected_components(n, src[:-1], src[1:]).tolist())) == n


def _transitions(seed: int) -> tuple[Transitions, dict[int, dict[str, bool]]]:
    rng = random.Random(seed)
    n, edges = _random_graph(seed)
    names = ("a", "b", "c")
    values = {100 + s: {v: rng.random() < 0.5 for v in names} for s in range(n)}
    shifted = [(100 + s, 100 + t) for s, t in edges]
    return Transitions.of(sorted(values), shifted, values, names), values


def _goal(cur: Mapping[str, bool], nxt: Mapping[str, bool]) -> bool:
    return cur["a"] != nxt["b"] or (cur["c"] and nxt["c"])


@pytest.mark.parametrize("seed", range(20))
def test_a_formula_is_evaluated_per_distinct_valuation_as_per_transition(seed: int) -> None:
    graph, values = _transitions(seed)
    calls = 0

    def counted(cur: Mapping[str, bool], nxt: Mapping[str, bool]) -> bool:
        nonlocal calls
        calls += 1
        return _goal(cur, nxt)

    mask = graph.satisfying(counted, ["a", "c"], ["b", "c"])
    states = graph.states
    direct = [
        _goal(values[states[s]], values[states[t]])
        for s, t in zip(graph.src.tolist(), graph.dst.tolist(), strict=True)
    ]
    assert mask.tolist() == direct
    assert calls <= 16  # 2 current and 2 next variables


@pytest.mark.parametrize("seed", range(20))
def test_fair_components_are_the_cycles_that_avoid_the_goal_and_meet_every_mark(
    seed: int,
) -> None:
    graph, _ = _transitions(seed)
    goal = graph.satisfying(_goal, ["a", "c"], ["b", "c"])
    mark = graph.satisfying(lambda cur, nxt: nxt["a"], [], ["a"])
    found = graph.fair_components(~goal, [mark])
    # the direct search: networkx components of the avoiding transitions
    avoid = nx.DiGraph()
    avoid.add_nodes_from(graph.states)
    edges = list(zip(graph.src.tolist(), graph.dst.tolist(), strict=True))
    kept = [(graph.states[s], graph.states[t], k) for k, (s, t) in enumerate(edges) if not goal[k]]
    avoid.add_edges_from((s, t) for s, t, _ in kept)
    expected = []
    for component in nx.strongly_connected_components(avoid):
        inner = [k for s, t, k in kept if s in component and t in component]
        if inner and any(mark[k] for k in inner):
            expected.append(tuple(sorted(component)))
    assert found == sorted(expected)
