"""The map of a project as pieces for the lowering: load, add locative regions, decompose.

Uses :mod:`fprimepy.maps` (``load_map``, ``near``/``within``/``between``, ``decompose``,
``as_pieces``); the pieces' order fixes the region encoding. An LTLMoP project keeps the piece
numbers of its RegionMapping (``keep_numbering``) where its decomposition and ours agree.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.spec import ast
from fprimepy.spec.lowering import locative_key
from fprimepy.spec.project import Project
from fprimepy.spec.regions import Regions, make_encoding

__all__ = ("decompose_project", "locatives")


def _maps() -> Any:
    return importlib.import_module("fprimepy.maps")


def locatives(nodes: Iterable[Any]) -> list[ast.Near | ast.Between]:
    found: dict[str, ast.Near | ast.Between] = {}
    for node in nodes:
        if isinstance(node, ast.Near | ast.Between):
            found.setdefault(locative_key(node), node)
    return list(found.values())


def decompose_project(
    project: Project, locatives: list[ast.Near | ast.Between]
) -> tuple[Any, Regions]:
    maps = _maps()
    assert project.map_path is not None
    region_map = maps.load_map(project.map_path)
    if locatives:
        if not project.options.decompose:
            first = locatives[0]
            raise InputError(
                "locative phrases (near, within, between) need 'decompose: true'",
                Location(project.source.file, first.pos.line, first.pos.column),
                source_line=project.source.line(first.pos.line),
            )
        added = []
        for node in locatives:
            try:
                if isinstance(node, ast.Between):
                    added.append(maps.between(region_map, node.first, node.second))
                elif node.distance is None:
                    added.append(maps.near(region_map, node.region))
                else:
                    added.append(maps.within(region_map, node.region, node.distance))
            except InputError as exc:
                raise InputError(
                    exc.message,
                    Location(project.source.file, node.pos.line, node.pos.column),
                    source_line=project.source.line(node.pos.line),
                ) from None
        region_map = region_map.with_regions(*added)
    if project.options.decompose:
        decomposition = maps.decompose(region_map, convexify=project.options.convexify)
        if project.region_mapping:  # an LTLMoP project: its own piece numbers
            decomposition = maps.keep_numbering(decomposition, project.region_mapping)
    else:
        decomposition = maps.as_pieces(region_map)
    pieces = [p.name for p in decomposition.pieces]
    graph = decomposition.adjacency
    adjacency = {p: frozenset(graph.neighbors(p)) if p in graph else frozenset() for p in pieces}
    mapping = {k: tuple(v) for k, v in decomposition.mapping.items()}
    excluded = {r.name for r in region_map.obstacles}
    if region_map.boundary is not None:
        excluded.add(region_map.boundary.name)
    encoding = make_encoding(pieces, project.options.region_encoding)
    regions = Regions(encoding, mapping, adjacency, frozenset(excluded - set(mapping)))
    return decomposition, regions
