"""Strongly connected components of an explicit strategy's graph, for the liveness check.

Tarjan's algorithm (R. Tarjan, "Depth-first search and linear graph algorithms", SIAM J. Comput.
1(2), 1972), written iteratively over integer states and adjacency lists: linear in states plus
transitions, with no recursion (a strategy may be thousands of states deep), and without the
per-edge cost of building a general graph object, which the check pays once per system goal.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

__all__ = ("strongly_connected_components",)


def strongly_connected_components(
    nodes: Sequence[int], successors: Mapping[int, Sequence[int]]
) -> list[list[int]]:
    """The strongly connected components of the graph over ``nodes`` whose edges are
    ``successors`` (a node missing from it has none; successors outside ``nodes`` are ignored).

    Every node is in exactly one component; a node on no cycle is a component of its own.
    """
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    components: list[list[int]] = []
    members = set(nodes)
    counter = 0
    for root in nodes:
        if root in index:
            continue
        # each frame: a node and the position of the next successor to look at
        work: list[tuple[int, int]] = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, position = work[-1]
            nexts = successors.get(node, ())
            if position < len(nexts):
                work[-1] = (node, position + 1)
                child = nexts[position]
                if child not in members:
                    continue
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, 0))
                elif child in on_stack and index[child] < low[node]:
                    low[node] = index[child]
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                if low[node] < low[parent]:
                    low[parent] = low[node]
            if low[node] == index[node]:
                component: list[int] = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                components.append(component)
    return components
