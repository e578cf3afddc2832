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

The reader parses a large file in pieces (:func:`loads_in_pieces`: no call into the C parser reads
more than 64 K characters of structure), so that a thread reading a 50 MB strategy (the executor's
``LOAD_STRATEGY``) does not hold the interpreter lock for seconds and stall the event loop.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Mapping
from typing import Any

from fprimepy.errors import InputError, Location
from fprimepy.logic.automaton import Automaton, AutState, CounterAutState
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.types import StateId, VarName

__all__ = ("FORMAT_NAME", "from_json", "loads_in_pieces", "to_json")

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


_WHITESPACE = re.compile(r"[ \t\n\r]*")
_DECODER = json.JSONDecoder()
_scanstring: Callable[[str, int], tuple[str, int]] = json.decoder.scanstring  # type: ignore[attr-defined]
_FIRST_PIECE = 1 << 10
_LARGEST_PIECE = 1 << 16


_DEEP = (None, -1)
"""What :func:`_piece` returns for a container nested deeper than the C decoder goes."""


def _piece(text: str, at: int) -> tuple[Any, int] | None:
    """The JSON container at ``at`` and where it ends, parsed by the C decoder from a slice of at
    most :data:`_LARGEST_PIECE` characters; ``None`` if it is larger, bad, or not a container (a
    scalar cut by a slice could look whole); :data:`_DEEP` if it is nested too deep."""
    if text[at : at + 1] not in ("{", "["):
        return None
    size = _FIRST_PIECE
    while size <= _LARGEST_PIECE:
        try:
            value, end = _DECODER.raw_decode(text[at : at + size])
        except RecursionError:
            return _DEEP  # a larger slice is no shallower
        except json.JSONDecodeError:
            if at + size >= len(text):
                return None
            size *= 4
            continue
        return value, at + end
    return None


def loads_in_pieces(text: str) -> Any:
    """``json.loads(text)`` (the same values, the same errors), in pieces for a large text.

    Containers larger than a piece are walked here, iteratively (any depth); what fits in a piece
    is parsed by the C decoder. So no call holds the interpreter lock for long (a long string or
    number is the one exception), and other threads (the event loop) keep running.

    Raises:
        json.JSONDecodeError: where the text is not JSON.
    """
    if len(text) <= _LARGEST_PIECE:
        return json.loads(text)

    # below a container nested too deep for the C decoder, its descendants are walked here and
    # tried again only 1, 2, 4, .. levels further down (a 100,000-deep list: 17 tries, not 100,000)
    deep_from: int | None = None
    next_try, gap = 0, 1

    def value_at(at: int, depth: int) -> tuple[Any, int, bool]:
        """The value at ``at``, ``depth`` containers deep (an empty container to fill when it is
        large), its end (after the opening bracket of a large container), and whether it is
        such a container."""
        nonlocal deep_from, next_try, gap
        if deep_from is not None and depth <= deep_from:
            deep_from, next_try, gap = None, 0, 1
        if depth >= next_try:
            got = _piece(text, at)
            if got is _DEEP:
                deep_from = depth if deep_from is None else deep_from
                next_try, gap = depth + gap, gap * 2
            elif got is not None:
                return got[0], got[1], False
        opening = text[at : at + 1]
        if opening == "{":
            return {}, at + 1, True
        if opening == "[":
            return [], at + 1, True
        value, end = _DECODER.raw_decode(text, at)  # a long scalar, or the error where it is
        return value, end, False

    def fail(message: str, at: int) -> json.JSONDecodeError:
        return json.JSONDecodeError(message, text, at)

    def skip(at: int) -> int:
        found = _WHITESPACE.match(text, at)
        assert found is not None
        return found.end()

    result, at, large = value_at(skip(0), 0)
    frames: list[list[Any]] = [[result, False]] if large else []  # [container, has an item]
    while frames:
        frame = frames[-1]
        container, started = frame
        at = skip(at)
        closing = "}" if isinstance(container, dict) else "]"
        if text.startswith(closing, at):
            frames.pop()
            at += 1
            continue
        if started:
            if not text.startswith(",", at):
                raise fail("Expecting ',' delimiter", at)
            at = skip(at + 1)
        frame[1] = True
        if isinstance(container, dict):
            if not text.startswith('"', at):
                raise fail("Expecting property name enclosed in double quotes", at)
            key, at = _scanstring(text, at + 1)
            at = skip(at)
            if not text.startswith(":", at):
                raise fail("Expecting ':' delimiter", at)
            value, at, large = value_at(skip(at + 1), len(frames))
            container[key] = value
        else:
            value, at, large = value_at(at, len(frames))
            container.append(value)
        if large:
            frames.append([value, False])
    at = skip(at)
    if at != len(text):
        raise fail("Extra data", at)
    return result


def from_json(text: str, *, file: str | None = None) -> Automaton:
    """Read the JSON written by :func:`to_json`.

    Raises:
        InputError: if the text is not JSON or not an automaton (missing fields, wrong types,
            successors that are not states).
    """
    reader = _Reader(file)
    try:
        doc = loads_in_pieces(text)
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
