"""The verifier's strongly connected components agree with networkx's, at any depth."""

from __future__ import annotations

import random

import networkx as nx
import pytest

from fprimepy.verify.graphs import strongly_connected_components


def _as_sets(components: list[list[int]]) -> set[frozenset[int]]:
    return {frozenset(c) for c in components}


@pytest.mark.parametrize("seed", range(40))
def test_components_are_networkx_components_on_random_graphs(seed: int) -> None:
    rng = random.Random(seed)
    n = rng.randint(1, 60)
    edges = [(rng.randrange(n), rng.randrange(n)) for _ in range(rng.randint(0, 3 * n))]
    successors: dict[int, list[int]] = {}
    for s, t in edges:
        successors.setdefault(s, []).append(t)
    graph = nx.DiGraph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from(edges)
    found = strongly_connected_components(list(range(n)), successors)
    assert sorted(len(c) for c in found) == sorted(
        len(c) for c in nx.strongly_connected_components(graph)
    )
    assert _as_sets(found) == {frozenset(c) for c in nx.strongly_connected_components(graph)}
    assert sorted(s for c in found for s in c) == list(range(n))  # each node exactly once


def test_a_chain_100000_deep_is_walked_without_recursion() -> None:
    n = 100_000
    successors = {i: [i + 1] for i in range(n - 1)}
    successors[n - 1] = [0]  # one cycle through every node
    assert [len(c) for c in strongly_connected_components(list(range(n)), successors)] == [n]
    del successors[n - 1]  # a chain: every node alone
    assert len(strongly_connected_components(list(range(n)), successors)) == n


def test_successors_outside_the_nodes_are_ignored() -> None:
    assert _as_sets(strongly_connected_components([1, 2], {1: [2, 9], 2: [1]})) == {
        frozenset({1, 2})
    }
