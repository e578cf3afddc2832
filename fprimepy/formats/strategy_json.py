"""fprimepy's JSON form of a strategy automaton: every state with its inputs, outputs, rank,
region and successors, the initial states, the variable lists and the region encoding.

::

    {"format": "fprimepy-automaton", "version": 1,
     "env_vars": ["person"], "sys_vars": ["radio", "bit0", "bit1"],
     "initial": [0],
     "region_encoding": {"regions": ["r1", ...], "bits": ["bit0", "bit1"], "scheme": "binary"},
     "meta": {},
     "states": [{"id": 0, "rank": 0, "inputs": {"person": false}, "outputs": {...},
                 "region": "r1", "successors": [1, 2]}, ...]}

A counterstrategy state also has ``"env_goal"`` (the ``i`` of LTLMoP's rank ``(i,j)``). ``region``
is written for readers' convenience; the reader recomputes it from the bits.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.logic.automaton import Automaton, AutState, CounterAutState
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.types import StateId, VarName

__all__ = ("FORMAT_NAME", "from_json", "to_json")

FORMAT_NAME = "fprimepy-automaton"
_VERSION = 1


def _state_json(aut: Automaton, state: AutState) -> dict[str, Any]:
    data: dict[str, Any] = {"id": state.id, "rank": state.rank}
    if isinstance(state, CounterAutState):
        data["env_goal"] = state.env_goal
    data["inputs"] = {v: bool(state.inputs[v]) for v in aut.env_vars}
    data["outputs"] = {v: bool(state.outputs[v]) for v in aut.sys_vars}
    if aut.region_encoding is not None:
        data["region"] = aut.region_encoding.region_of(state.outputs)
    data["successors"] = list(state.successors)
    return data


def to_json(aut: Automaton, *, indent: int | None = 1) -> str:
    """The automaton as JSON text (states in id order)."""
    enc = aut.region_encoding
    doc: dict[str, Any] = {
        "format": FORMAT_NAME,
        "version": _VERSION,
        "env_vars": list(aut.env_vars),
        "sys_vars": list(aut.sys_vars),
        "initial": list(aut.initial),
        "region_encoding": (
            None
            if enc is None
            else {"regions": list(enc.regions), "bits": list(enc.bits), "scheme": enc.scheme}
        ),
        "meta": dict(aut.meta),
        "states": [_state_json(aut, aut.states[sid]) for sid in sorted(aut.states)],
    }
    return json.dumps(doc, indent=indent) + "\n"


class _Reader:
    def __init__(self, file: str | None) -> None:
        self.file = file

    def fail(self, message: str) -> InputError:
        return InputError(message, Location(self.file))

    def field(self, obj: Mapping[str, Any], key: str, kind: type, what: str) -> Any:
        if key not in obj:
            raise self.fail(f"{what}: missing field {key!r}")
        value = obj[key]
        if kind is int and isinstance(value, bool):
            raise self.fail(f"{what}: field {key!r} must be a whole number")
        if not isinstance(value, kind):
            raise self.fail(f"{what}: field {key!r} must be a {kind.__name__}")
        return value

    def names(self, obj: Mapping[str, Any], key: str) -> tuple[VarName, ...]:
        values = self.field(obj, key, list, "automaton")
        if not all(isinstance(v, str) for v in values):
            raise self.fail(f"automaton: {key!r} must list proposition names")
        return tuple(values)

    def values(
        self, obj: Mapping[str, Any], key: str, names: tuple[VarName, ...], what: str
    ) -> dict[VarName, bool]:
        raw = self.field(obj, key, dict, what)
        if set(raw) != set(names):
            missing = sorted(set(names) - set(raw))
            extra = sorted(set(raw) - set(names))
            raise self.fail(
                f"{what}: {key} must give exactly {list(names)} (missing {missing}, extra {extra})"
            )
        out: dict[VarName, bool] = {}
        for n in names:
            v = raw[n]
            if isinstance(v, bool):
                out[n] = v
            elif v in (0, 1):
                out[n] = bool(v)
            else:
                raise self.fail(f"{what}: value of {n!r} must be true/false or 0/1")
        return out

    def encoding(self, raw: Any) -> RegionEncoding | None:
        if raw is None:
            return None
        if not isinstance(raw, dict):
            raise self.fail("automaton: 'region_encoding' must be an object or null")
        regions = self.names(raw, "regions")
        bits = self.names(raw, "bits")
        scheme = raw.get("scheme", "binary")
        if scheme not in ("binary", "onehot"):
            raise self.fail(f"region_encoding: unknown scheme {scheme!r} (binary or onehot)")
        return RegionEncoding(regions, bits, "binary" if scheme == "binary" else "onehot")

    def state(self, raw: Any, env: tuple[VarName, ...], sys: tuple[VarName, ...]) -> AutState:
        if not isinstance(raw, dict):
            raise self.fail("automaton: each state must be an object")
        sid: int = self.field(raw, "id", int, "state")
        what = f"state {sid}"
        rank: int = self.field(raw, "rank", int, what) if "rank" in raw else 0
        inputs = self.values(raw, "inputs", env, what)
        outputs = self.values(raw, "outputs", sys, what)
        succ = self.field(raw, "successors", list, what)
        if not all(isinstance(s, int) and not isinstance(s, bool) for s in succ):
            raise self.fail(f"{what}: successors must be state ids")
        if "env_goal" in raw:
            env_goal: int = self.field(raw, "env_goal", int, what)
            return CounterAutState(sid, inputs, outputs, rank, tuple(succ), env_goal=env_goal)
        return AutState(sid, inputs, outputs, rank, tuple(succ))


def from_json(text: str, *, file: str | None = None) -> Automaton:
    """Read the JSON written by :func:`to_json`.

    Raises:
        InputError: if the text is not JSON or not an automaton (missing fields, wrong types,
            successors that are not states).
    """
    reader = _Reader(file)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"not JSON: {exc.msg}", Location(file, exc.lineno, exc.colno)) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT_NAME:
        raise reader.fail(f'not an fprimepy automaton (expected "format": "{FORMAT_NAME}")')
    env = reader.names(doc, "env_vars")
    sys = reader.names(doc, "sys_vars")
    raw_states = reader.field(doc, "states", list, "automaton")
    states: dict[StateId, AutState] = {}
    for raw in raw_states:
        state = reader.state(raw, env, sys)
        if state.id in states:
            raise reader.fail(f"state {state.id} is defined twice")
        states[state.id] = state
    for state in states.values():
        for s in state.successors:
            if s not in states:
                raise reader.fail(f"state {state.id} has successor {s}, which is not a state")
    initial = reader.field(doc, "initial", list, "automaton")
    for s in initial:
        if s not in states:
            raise reader.fail(f"initial state {s} is not a state")
    meta_raw = doc.get("meta", {})
    if not isinstance(meta_raw, dict):
        raise reader.fail("automaton: 'meta' must be an object")
    meta = {str(k): str(v) for k, v in meta_raw.items()}
    return Automaton(
        env, sys, states, tuple(initial), reader.encoding(doc.get("region_encoding")), meta
    )
