"""Large strategy files are read in small steps (issue #14): no call into C parses a whole 50 MB
file while holding the interpreter lock, so a thread reading one does not stall the event loop."""

from __future__ import annotations

import json
import random
from typing import Any

import pytest

from fprimepy.formats import aut as aut_format
from fprimepy.formats import from_json, parse_aut_text, strategy_json, to_aut_text, to_json
from fprimepy.formats.strategy_json import loads_in_pieces
from fprimepy.logic import Automaton, AutState


def _document(rng: random.Random, depth: int = 0) -> Any:
    roll = rng.random()
    if depth > 4 or roll < 0.3:
        return rng.choice([1, -2.5, 1e5, "x", 'a"b', True, False, None, "", 2**70, "ü\n", -0.0])
    if roll < 0.65:
        return [_document(rng, depth + 1) for _ in range(rng.randint(0, 5))]
    keys = ["a", "bb", "ccc", "d"]
    return {rng.choice(keys): _document(rng, depth + 1) for _ in range(rng.randint(0, 5))}


def _outcome(loads: Any, text: str) -> tuple[Any, ...]:
    try:
        return ("value", json.dumps(loads(text)))
    except json.JSONDecodeError as exc:
        return ("error", exc.msg, exc.pos)


def test_loads_in_pieces_is_json_loads(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same values and the same errors, at the same places, for valid and damaged texts."""
    monkeypatch.setattr(strategy_json, "_FIRST_PIECE", 4)
    monkeypatch.setattr(strategy_json, "_LARGEST_PIECE", 16)  # every path taken on small texts
    rng = random.Random(14)
    for _ in range(3000):
        text = json.dumps(_document(rng), indent=rng.choice([None, 1]))
        texts = [text, f" {text} x", text + "]"]
        for _ in range(3):
            at = rng.randrange(len(text))
            texts += [
                text[:at] + text[at + 1 :],
                text[:at] + rng.choice(',:[]{}" 1x\\.e-') + text[at:],
                text[:at],
            ]
        for variant in texts:
            assert _outcome(loads_in_pieces, variant) == _outcome(json.loads, variant), variant


def test_loads_in_pieces_has_no_recursion_limit() -> None:
    deep = "[" * 100_000 + "]" * 100_000
    value = loads_in_pieces(deep)
    for _ in range(99_999):
        (value,) = value
    assert value == []


def _big(states: int) -> Automaton:
    def state(i: int) -> AutState:
        nxt = (i // 2 + 1) % (states // 2) * 2
        return AutState(i, {"e": bool(i % 2)}, {"a": False, "b": True}, 0, (nxt, nxt + 1))

    return Automaton(("e",), ("a", "b"), {i: state(i) for i in range(states)}, (0,))


def test_a_large_json_strategy_is_parsed_in_small_pieces(monkeypatch: pytest.MonkeyPatch) -> None:
    aut = _big(2000)
    text = to_json(aut)
    assert len(text) > 300_000  # far more than a piece
    longest = 0
    decode = strategy_json._DECODER.raw_decode

    def measured(s: str, idx: int = 0) -> tuple[Any, int]:
        nonlocal longest
        value, end = decode(s, idx)
        longest = max(longest, end - idx)
        return value, end

    monkeypatch.setattr(strategy_json._DECODER, "raw_decode", measured)
    monkeypatch.setattr(json, "loads", lambda *a, **k: pytest.fail("the whole text parsed at once"))
    assert from_json(text) == aut
    assert 0 < longest <= 1 << 16


def test_aut_lines_are_split_as_splitlines_splits_them() -> None:
    rng = random.Random(14)
    pieces = ["a", " ", "\n", "\r", "\r\n", "\x0b", "\x0c", "\x1c", "\x1e", "\x85", "\u2028", "é"]
    for _ in range(5000):
        text = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 12)))
        assert list(aut_format._lines(text)) == text.splitlines()
    aut = _big(2000)
    assert parse_aut_text(to_aut_text(aut), env_vars=["e"]).states == aut.states
