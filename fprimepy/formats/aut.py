"""LTLMoP's ``.aut`` strategy automaton text (JTLV ``GROneGame.java``, read by LTLMoP's ``fsa.py``).

One block per state::

    State 0 with rank 0 -> <person:0, radio:0, bit0:0, bit1:0>
        With successors : 1, 2

Inputs come first, then outputs (actions, customs, internal propositions, then the region bits
``bit0..``, bit0 the most significant). A state without successors prints ``With no successors.``
Counterstrategies (the environment's strategy for an unrealizable specification) print the rank as
``(i,j)``: environment goal ``i`` is pursued while system goal ``j`` is prevented (``-1``: none
yet). The file carries no variable lists: which propositions are inputs is told by the caller
(or by the ``.spec`` file beside the ``.aut``, the way LTLMoP does it).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from fprimepy.errors import InputError, Location
from fprimepy.logic.automaton import Automaton, AutState, CounterAutState
from fprimepy.logic.game import RegionEncoding
from fprimepy.logic.types import StateId, VarName

__all__ = ("INITIAL_BY_VALUATION", "CounterAutState", "parse_aut_text", "to_aut_text")

INITIAL_BY_VALUATION = "by-valuation"
"""``Automaton.meta["initial"]`` when the initial states are the ones satisfying the initial
conditions (an ``.aut`` file does not mark them)."""

_STATE = re.compile(
    r"^State\s+(?P<id>\d+)\s+with\s+rank\s+(?P<rank>[\d(),\s-]+?)\s*->\s*<(?P<vals>[^>]*)>\s*$"
)
_SUCCESSORS = re.compile(r"^With\s+successors\s*:\s*(?P<ids>[\d,\s]*)$")
_NO_SUCCESSORS = re.compile(r"^With\s+no\s+successors\.?$")
_VALUE = re.compile(r"^(?P<name>\w+):(?P<value>[01])$")
_PAIR_RANK = re.compile(r"^\(\s*(-?\d+)\s*,\s*(-?\d+)\s*\)$")


def _rank_text(state: AutState) -> str:
    if isinstance(state, CounterAutState):
        return f"({state.env_goal},{state.rank})"
    return str(state.rank)


def to_aut_text(aut: Automaton) -> str:
    """The automaton in LTLMoP's ``.aut`` text: inputs first, then outputs, ``0``/``1`` values.

    Outputs keep their order, except that the region bits come last, as LTLMoP writes them.
    """
    bits = aut.region_encoding.bits if aut.region_encoding is not None else ()
    outputs = [v for v in aut.sys_vars if v not in bits] + [v for v in bits if v in aut.sys_vars]
    lines: list[str] = []
    for sid in sorted(aut.states):
        state = aut.states[sid]
        values = [f"{v}:{int(state.inputs[v])}" for v in aut.env_vars]
        values += [f"{v}:{int(state.outputs[v])}" for v in outputs]
        lines.append(f"State {sid} with rank {_rank_text(state)} -> <{', '.join(values)}>")
        if state.successors:
            lines.append("\tWith successors : " + ", ".join(str(s) for s in state.successors))
        else:
            lines.append("\tWith no successors.")
    return "\n".join(lines) + "\n" if lines else ""


def _parse_rank(text: str, where: Location) -> tuple[int, int | None]:
    """``(rank, env_goal)``: ``"2"`` is ``(2, None)``, ``"(0,-1)"`` is ``(-1, 0)``."""
    text = text.strip()
    pair = _PAIR_RANK.match(text)
    if pair is not None:
        return int(pair.group(2)), int(pair.group(1))
    try:
        return int(text), None
    except ValueError:
        raise InputError(f"bad rank {text!r}: expected a number or a pair '(i,j)'", where) from None


def _parse_values(text: str, where: Location) -> list[tuple[VarName, bool]]:
    values: list[tuple[VarName, bool]] = []
    for item in (t.strip() for t in text.split(",")):
        if not item:
            continue
        m = _VALUE.match(item)
        if m is None:
            raise InputError(
                f"bad proposition value {item!r}: expected 'name:0' or 'name:1'", where
            )
        values.append((m.group("name"), m.group("value") == "1"))
    return values


@dataclass
class _Block:
    sid: StateId
    rank: int
    env_goal: int | None
    values: list[tuple[VarName, bool]]
    line: int
    successors: tuple[StateId, ...] | None = None


# a line and its end, as str.splitlines() splits them
_LINE = re.compile(
    r"([^\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]*)(?:\r\n|[\n\r\x0b\x0c\x1c-\x1e\x85\u2028\u2029])?"
)


def _lines(text: str) -> Iterator[str]:
    """``text.splitlines()``, one line at a time (a thread reading a large file then never holds
    the interpreter lock for long, and no list of every line is made)."""
    at, end = 0, len(text)
    while at < end:
        line = _LINE.match(text, at)
        assert line is not None
        yield line.group(1)
        at = line.end()


def _blocks(text: str, file: str | None) -> list[_Block]:
    blocks: list[_Block] = []
    for number, raw in enumerate(_lines(text), start=1):
        line = raw.strip()
        if not line:
            continue
        where = Location(file, number, 1)
        state = _STATE.match(line)
        if state is not None:
            rank, env_goal = _parse_rank(state.group("rank"), where)
            values = _parse_values(state.group("vals"), where)
            blocks.append(_Block(int(state.group("id")), rank, env_goal, values, number))
            continue
        succ = _SUCCESSORS.match(line)
        if succ is not None or _NO_SUCCESSORS.match(line):
            if not blocks or blocks[-1].successors is not None:
                raise InputError(
                    "successor line without a 'State N with rank R' line", where, source_line=raw
                )
            ids = succ.group("ids") if succ is not None else ""
            blocks[-1].successors = tuple(int(t) for t in re.split(r"[,\s]+", ids) if t)
            continue
        if line.startswith("State "):
            raise InputError(
                "bad state line: expected 'State N with rank R -> <name:0, ...>'",
                where,
                source_line=raw,
            )
        # Anything else (JTLV's "Removed 94 stutter states." banner, comments) is not part of the
        # automaton; LTLMoP's fsa.py skips it the same way.
    return blocks


def parse_aut_text(
    text: str,
    *,
    env_vars: Sequence[VarName] | None = None,
    sys_vars: Sequence[VarName] | None = None,
    region_encoding: RegionEncoding | None = None,
    file: str | None = None,
) -> Automaton:
    """Read LTLMoP ``.aut`` text.

    Propositions in ``env_vars`` are inputs; when only ``sys_vars`` is given, every other
    proposition is an input; when neither is given, every proposition is an output. The file does
    not mark initial states: LTLMoP's executor starts in any state whose valuation matches the
    initial conditions. So every state is listed as initial and ``meta["initial"]`` is
    ``"by-valuation"``: a state is initial when it satisfies the game's initial conditions.

    Raises:
        InputError: on a malformed line, a duplicate state, a successor that is not a state, or a
            state whose propositions differ from the first state's.
    """
    blocks = _blocks(text, file)
    if not blocks:
        raise InputError(
            "no 'State N with rank R -> <...>' line: not an .aut file", Location(file, 1, 1)
        )
    names = [n for n, _ in blocks[0].values]
    env: tuple[VarName, ...]
    sys: tuple[VarName, ...]
    if env_vars is not None:
        env_set = set(env_vars)
        env = tuple(n for n in names if n in env_set)
        sys = tuple(n for n in names if n not in env_set)
    elif sys_vars is not None:
        sys_set = set(sys_vars)
        env = tuple(n for n in names if n not in sys_set)
        sys = tuple(n for n in names if n in sys_set)
    else:
        env, sys = (), tuple(names)
    is_counter = any(b.env_goal is not None for b in blocks)
    states: dict[StateId, AutState] = {}
    for b in blocks:
        where = Location(file, b.line, 1)
        if b.sid in states:
            raise InputError(f"state {b.sid} is defined twice", where)
        if [n for n, _ in b.values] != names:
            raise InputError(
                f"state {b.sid} lists propositions {[n for n, _ in b.values]}, "
                f"but the first state lists {names}",
                where,
            )
        values = dict(b.values)
        inputs = {v: values[v] for v in env}
        outputs = {v: values[v] for v in sys}
        successors = b.successors or ()
        if is_counter:
            states[b.sid] = CounterAutState(
                b.sid, inputs, outputs, b.rank, successors, env_goal=b.env_goal or 0
            )
        else:
            states[b.sid] = AutState(b.sid, inputs, outputs, b.rank, successors)
    for b in blocks:
        for s in b.successors or ():
            if s not in states:
                raise InputError(
                    f"state {b.sid} has successor {s}, which is not a state",
                    Location(file, b.line, 1),
                )
    meta = {
        "format": "aut",
        "kind": "counterstrategy" if is_counter else "strategy",
        "initial": INITIAL_BY_VALUATION,
    }
    return Automaton(env, sys, states, tuple(states), region_encoding, meta)
