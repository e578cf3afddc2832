"""The file of a symbolic strategy: what is written is read back the same, what is not one is refused."""

from __future__ import annotations

import json
import random
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from fprimepy.errors import InputError
from fprimepy.formats import from_bdd_json, is_bdd_json, read_strategy, to_bdd_json, write_automaton
from fprimepy.logic import Automaton, SymbolicAutomaton
from fprimepy.synth import solve
from tests.mission.test_symbolic_executor import patrol_game, symbolic_patrol
from tests.synth.test_controller import moves_of
from tests.synth.test_strategy import door_game


def test_a_symbolic_strategy_reads_back_with_the_same_states_and_moves() -> None:
    written = symbolic_patrol()
    text = to_bdd_json(written)
    assert is_bdd_json(text)
    read = from_bdd_json(text)
    assert read.bdd is not written.bdd  # a fresh manager
    assert (read.env_vars, read.sys_vars, read.sizes) == (
        written.env_vars,
        written.sys_vars,
        written.sizes,
    )
    assert read.region_encoding == written.region_encoding
    assert read.meta == written.meta
    assert [read.state(s) for s in range(len(read))] == [
        written.state(s) for s in range(len(written))
    ]
    for sid in range(len(written)):
        for sensed in moves_of(written, sid):
            assert read.step(sid, sensed) == written.step(sid, sensed)


def test_a_long_random_run_is_the_same_on_the_written_and_the_read_strategy() -> None:
    written = solve(door_game()).controller()
    read = from_bdd_json(to_bdd_json(written))
    rng = random.Random(3)
    first = written.initial_state({})
    assert first is not None and first == read.initial_state({})
    here = first
    for _ in range(100):
        sensed = rng.choice(moves_of(written, here))
        a, b = written.step(here, sensed), read.step(here, sensed)
        assert a is not None and a == b
        here = a


def test_each_node_is_one_line_and_refers_only_to_earlier_ones() -> None:
    text = to_bdd_json(symbolic_patrol())
    data = json.loads(text)
    rows = text.split('"nodes": [\n', 1)[1].splitlines()[:-1]
    assert len(rows) == len(data["nodes"])
    for k, (_, low, high) in enumerate(data["nodes"]):
        assert low < k + 2 and high < k + 2


def test_read_strategy_tells_symbolic_and_explicit_files_apart(
    tmp_path: pytest.TempPathFactory,
) -> None:

    folder = Path(str(tmp_path))
    symbolic = folder / "s.bdd.json"
    symbolic.write_text(to_bdd_json(symbolic_patrol()), encoding="utf-8")
    explicit = write_automaton(
        solve(patrol_game(), semantics="robotics").strategy(), folder / "e.json"
    )
    assert isinstance(read_strategy(symbolic), SymbolicAutomaton)
    assert isinstance(read_strategy(explicit), Automaton)


def _edited(change: Callable[[dict[str, Any]], object]) -> str:
    data = json.loads(to_bdd_json(symbolic_patrol()))
    change(data)
    return json.dumps(data)


def _set(*path: str | int, to: object) -> Callable[[dict[str, Any]], object]:
    def change(data: dict[str, Any]) -> None:
        here: Any = data
        for key in path[:-1]:
            here = here[key]
        here[path[-1]] = to

    return change


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (_set("version", to=7), "not a symbolic strategy: version 7; this fprimepy reads 1"),
        (_set("nodes", 0, to=[0, 5, 1]), "node 0 must be [variable, low, high] over earlier nodes"),
        (
            _set("nodes", 0, to=[99, 0, 1]),
            "node 0 must be [variable, low, high] over earlier nodes",
        ),
        (_set("roots", "init", to=10**6), "root init must be a node reference"),
        (_set("roots", "moves", to=[]), "roots 'moves' must be a non-empty list"),
        (lambda d: d["roots"]["reach"].append(1), "must have one entry per goal"),
        (
            lambda d: d["variables"].remove("enemy"),
            "'variables' must name each variable once (enemy)",
        ),
        (_set("env_vars", to="enemy"), "'env_vars' must be a list of names"),
        (
            _set("region_encoding", to={"bits": []}),
            "'region_encoding' needs regions, bits and scheme",
        ),
    ],
)
def test_a_damaged_file_is_refused_saying_what_is_wrong(
    change: Callable[[dict[str, Any]], object], message: str
) -> None:
    with pytest.raises(InputError) as caught:
        from_bdd_json(_edited(change), file="s.bdd.json")
    assert message in str(caught.value)
    assert str(caught.value).startswith("s.bdd.json: not a symbolic strategy: ")


def test_text_that_is_not_json_is_refused_with_its_line_and_column() -> None:
    with pytest.raises(InputError) as caught:
        from_bdd_json('{"format": "fprimepy-symbolic-strategy",\n  oops}', file="s.bdd.json")
    assert str(caught.value).startswith("s.bdd.json:2:3: not JSON: ")
