"""fprimepy's file of a symbolic strategy (:class:`~fprimepy.logic.SymbolicAutomaton`): JSON.

One self-contained object, read without the solver and on either BDD library::

    {"format": "fprimepy-symbolic-strategy", "version": 1,
     "env_vars": [..], "sys_vars": [..], "meta": {..},
     "region_encoding": {"regions": [..], "bits": [..], "scheme": "binary"} | null,
     "variables": ["x", "x'", ..],          # the BDD variables, in the writer's order
     "nodes": [[var, low, high], ..],       # node k is reference k + 2
     "roots": {"moves": [..], "goals": [..], "reach": [..], "init": R, "assumptions": R}}

A reference is ``0`` (FALSE), ``1`` (TRUE) or ``k + 2`` for ``nodes[k]``, the function
``if variables[var] then high else low``; a node refers only to earlier ones, so the file is read
in one pass. Nodes are cofactors, not the library's complemented edges, so the table is the same
whatever library wrote it.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.symbolic_automaton import Bdd, Node, SymbolicAutomaton, open_manager, primed

__all__ = ("FORMAT", "from_bdd_json", "is_bdd_json", "to_bdd_json")

FORMAT = "fprimepy-symbolic-strategy"
_VERSION = 1
_LISTS = ("moves", "goals", "reach")


def is_bdd_json(head: str) -> bool:
    """Whether the text (its first few hundred characters suffice) is a symbolic strategy."""
    return f'"format": "{FORMAT}"' in head[:400]


def _table(bdd: Bdd, roots: Sequence[Node]) -> tuple[list[str], list[list[int]], list[int]]:
    """The variables (in level order), the node table and each root's reference."""
    refs: dict[Node, int] = {bdd.false: 0, bdd.true: 1}
    nodes: list[list[int]] = []
    used: dict[str, int] = {}
    levels: dict[str, int] = {}
    for root in roots:
        stack: list[tuple[Node, bool]] = [(root, False)]
        while stack:
            u, expanded = stack.pop()
            if u in refs:
                continue
            level = bdd.succ(u)[0]
            name = bdd.var_at_level(level)
            low, high = bdd.let({name: False}, u), bdd.let({name: True}, u)
            if not expanded:
                stack.append((u, True))
                stack.extend((c, False) for c in (high, low) if c not in refs)
                continue
            if name not in used:
                used[name], levels[name] = len(used), level
            refs[u] = len(nodes) + 2
            nodes.append([used[name], refs[low], refs[high]])
    names = sorted(used, key=levels.__getitem__)
    renumber = {used[n]: k for k, n in enumerate(names)}
    table = [[renumber[v], lo, hi] for v, lo, hi in nodes]
    return names, table, [refs[r] for r in roots]


def to_bdd_json(automaton: SymbolicAutomaton) -> str:
    """The file's text (one line per node, so a diff or ``head`` stays readable)."""
    a = automaton
    roots = [*a.moves, *a.goals, *a.reach, a.init, a.assumptions]
    names, table, refs = _table(a.bdd, roots)
    declared = [*names, *(n for v in a.names for n in (v, primed(v)) if n not in set(names))]
    n = len(a.moves)
    encoding = None
    if a.region_encoding is not None:
        e = a.region_encoding
        encoding = {"regions": list(e.regions), "bits": list(e.bits), "scheme": e.scheme}
    head = {
        "format": FORMAT,
        "version": _VERSION,
        "env_vars": list(a.env_vars),
        "sys_vars": list(a.sys_vars),
        "meta": dict(a.meta),
        "region_encoding": encoding,
        "variables": declared,
        "roots": {
            "moves": refs[:n],
            "goals": refs[n : 2 * n],
            "reach": refs[2 * n : 3 * n],
            "init": refs[3 * n],
            "assumptions": refs[3 * n + 1],
        },
    }
    body = json.dumps(head)[:-1]
    rows = ",\n".join(json.dumps(row) for row in table)
    return f'{body}, "nodes": [\n{rows}\n]}}\n'


def _fail(message: str, file: str | None) -> InputError:
    return InputError(f"not a symbolic strategy: {message}", Location(file) if file else None)


def _names(data: dict[str, Any], key: str, file: str | None) -> tuple[str, ...]:
    value = data.get(key)
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise _fail(f"{key!r} must be a list of names", file)
    return tuple(value)


def from_bdd_json(text: str, *, file: str | None = None) -> SymbolicAutomaton:
    """Read a symbolic strategy into a fresh BDD manager.

    Raises:
        InputError: the text is not such a file (what is wrong, and where).
    """
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"not JSON: {exc.msg}", Location(file or "<strategy>", exc.lineno, exc.colno)
        ) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise _fail(f'no "format": "{FORMAT}"', file)
    if data.get("version") != _VERSION:
        raise _fail(f"version {data.get('version')!r}; this fprimepy reads {_VERSION}", file)
    env_vars, sys_vars = _names(data, "env_vars", file), _names(data, "sys_vars", file)
    variables = _names(data, "variables", file)
    missing = [n for v in (*env_vars, *sys_vars) for n in (v, primed(v)) if n not in variables]
    if missing or len(set(variables)) != len(variables):
        raise _fail(f"'variables' must name each variable once ({', '.join(missing)})", file)
    bdd = open_manager()
    bdd.declare(*variables)
    nodes = data.get("nodes")
    if not isinstance(nodes, list):
        raise _fail("'nodes' must be a list", file)
    built: list[Node] = [bdd.false, bdd.true]
    for k, row in enumerate(nodes):
        if (
            not isinstance(row, list)
            or len(row) != 3
            or not all(type(x) is int for x in row)
            or not 0 <= row[0] < len(variables)
            or not 0 <= row[1] < k + 2
            or not 0 <= row[2] < k + 2
        ):
            raise _fail(f"node {k} must be [variable, low, high] over earlier nodes", file)
        built.append(bdd.ite(bdd.var(variables[row[0]]), built[row[2]], built[row[1]]))
    roots = data.get("roots")
    if not isinstance(roots, dict):
        raise _fail("'roots' must be an object", file)

    def root(value: object, what: str) -> Node:
        if type(value) is not int or not 0 <= value < len(built):
            raise _fail(f"root {what} must be a node reference", file)
        return built[value]

    lists = {}
    for key in _LISTS:
        value = roots.get(key)
        if not isinstance(value, list) or not value:
            raise _fail(f"roots {key!r} must be a non-empty list", file)
        lists[key] = tuple(root(v, f"{key}[{i}]") for i, v in enumerate(value))
    if not len(lists["moves"]) == len(lists["goals"]) == len(lists["reach"]):
        raise _fail("roots 'moves', 'goals' and 'reach' must have one entry per goal", file)
    encoding = data.get("region_encoding")
    region_encoding = None
    if encoding is not None:
        try:
            region_encoding = RegionEncoding(
                tuple(encoding["regions"]), tuple(encoding["bits"]), encoding["scheme"]
            )
        except (KeyError, TypeError):
            raise _fail("'region_encoding' needs regions, bits and scheme", file) from None
    meta = data.get("meta", {})
    return SymbolicAutomaton(
        env_vars=env_vars,
        sys_vars=sys_vars,
        bdd=bdd,
        moves=lists["moves"],
        goals=lists["goals"],
        reach=lists["reach"],
        init=root(roots.get("init"), "init"),
        assumptions=root(roots.get("assumptions"), "assumptions"),
        region_encoding=region_encoding,
        meta={str(k): str(v) for k, v in meta.items()} if isinstance(meta, dict) else {},
    )
