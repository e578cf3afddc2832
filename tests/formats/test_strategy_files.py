"""Automaton files: LTLMoP's .aut (read and written), fprimepy JSON, DOT."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fprimepy.errors import InputError
from fprimepy.formats import (
    INITIAL_BY_VALUATION,
    CounterAutState,
    from_json,
    parse_aut_text,
    read_automaton,
    spec_sensors,
    to_aut_text,
    to_dot,
    to_json,
    write_automaton,
)
from fprimepy.logic import Automaton, AutState, RegionEncoding

DATA = Path(__file__).parent.parent / "data" / "aut"
ENC = RegionEncoding(("r1", "r2", "r3", "r4"), ("bit0", "bit1"))


def small() -> Automaton:
    return Automaton(
        env_vars=("person",),
        sys_vars=("radio", "bit0", "bit1"),
        states={
            0: AutState(
                0, {"person": False}, {"radio": False, "bit0": False, "bit1": False}, 0, (1, 2)
            ),
            1: AutState(
                1, {"person": False}, {"radio": False, "bit0": False, "bit1": True}, 1, (1,)
            ),
            2: AutState(2, {"person": True}, {"radio": True, "bit0": False, "bit1": False}, 1, ()),
        },
        initial=(0,),
        region_encoding=ENC,
    )


def test_aut_text_is_ltlmop_format() -> None:
    assert to_aut_text(small()) == (
        "State 0 with rank 0 -> <person:0, radio:0, bit0:0, bit1:0>\n"
        "\tWith successors : 1, 2\n"
        "State 1 with rank 1 -> <person:0, radio:0, bit0:0, bit1:1>\n"
        "\tWith successors : 1\n"
        "State 2 with rank 1 -> <person:1, radio:1, bit0:0, bit1:0>\n"
        "\tWith no successors.\n"
    )


def test_real_ltlmop_demo_aut_loads_with_sensors_from_the_spec_beside_it() -> None:
    aut = read_automaton(DATA / "demo.aut", region_encoding=ENC)
    assert len(aut) == 12
    assert aut.env_vars == ("person",)
    assert aut.sys_vars == ("radio", "bit0", "bit1")
    assert aut.states[11].successors == (0, 11)
    assert aut.states[5].rank == 1
    assert aut.region(5) == "r4"
    assert aut.meta["initial"] == INITIAL_BY_VALUATION
    assert aut.initial == tuple(range(12))


def test_aut_round_trips_byte_exact() -> None:
    text = (DATA / "demo.aut").read_text()
    aut = parse_aut_text(text, env_vars=("person",))
    assert to_aut_text(aut) == text


def test_jtlv_banner_and_no_successors_and_sparse_ids() -> None:
    aut = read_automaton(DATA / "icra10_head.aut", env_vars=("person", "hazardous_item"))
    assert sorted(aut.states) == [0, 1, 2, 4, 255]
    assert aut.states[0].successors == (1, 2, 4, 255)
    assert aut.states[2].successors == ()
    assert aut.sys_vars[:3] == ("bit0", "bit1", "bit2")
    assert aut.states[255].outputs["extinguish"] is True


def test_counterstrategy_rank_pairs() -> None:
    aut = read_automaton(DATA / "demo_counter.aut", sys_vars=("radio", "bit0", "bit1"))
    assert aut.meta["kind"] == "counterstrategy"
    first = aut.states[0]
    assert isinstance(first, CounterAutState)
    assert (first.env_goal, first.rank) == (0, -1)
    assert aut.env_vars == ("person",)
    assert to_aut_text(aut) == (DATA / "demo_counter.aut").read_text()


def test_without_variable_lists_every_proposition_is_an_output(tmp_path: Path) -> None:
    path = tmp_path / "lonely.aut"
    path.write_text((DATA / "demo.aut").read_text())
    aut = read_automaton(path)
    assert aut.env_vars == ()
    assert aut.sys_vars == ("person", "radio", "bit0", "bit1")


def test_spec_sensors_lists_enabled_sensors_only() -> None:
    text = (DATA / "demo.spec").read_text()
    assert spec_sensors(text) == ("person",)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("State 0 with rank 0 -> <a:0, b:2>\n", "bad proposition value 'b:2'"),
        ("State 0 with rank x -> <a:0>\n", "bad state line"),
        ("\tWith successors : 1\n", "successor line without"),
        ("State 0 with rank 0 -> <a:0>\n\tWith successors : 3\n", "successor 3, which is not"),
        ("State 0 with rank 0 -> <a:0>\nState 0 with rank 0 -> <a:1>\n", "defined twice"),
        ("State 0 with rank 0 -> <a:0>\nState 1 with rank 0 -> <b:1>\n", "lists propositions"),
        ("hello\n", "not an .aut file"),
    ],
)
def test_malformed_aut_points_at_the_line(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.aut"
    path.write_text(text)
    with pytest.raises(InputError, match=message) as info:
        read_automaton(path)
    assert str(info.value).startswith(f"{path}:")


def test_json_round_trip_keeps_everything(tmp_path: Path) -> None:
    aut = small()
    path = write_automaton(aut, tmp_path / "s.json")
    back = read_automaton(path)
    assert back == aut
    doc = json.loads(path.read_text())
    assert doc["states"][1]["region"] == "r2"
    assert doc["initial"] == [0]
    assert doc["region_encoding"] == {
        "regions": ["r1", "r2", "r3", "r4"],
        "bits": ["bit0", "bit1"],
        "scheme": "binary",
    }


def test_json_round_trip_of_a_counterstrategy() -> None:
    aut = parse_aut_text((DATA / "demo_counter.aut").read_text(), env_vars=("person",))
    back = from_json(to_json(aut))
    assert back == aut
    assert isinstance(back.states[2], CounterAutState)


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ("[1, 2]", "not an fprimepy automaton"),
        ('{"format": "fprimepy-automaton"}', "missing field 'env_vars'"),
        ("{not json", "not JSON"),
    ],
)
def test_malformed_json_is_an_input_error(doc: str, message: str) -> None:
    with pytest.raises(InputError, match=message):
        from_json(doc)


def test_json_state_values_must_match_variables() -> None:
    doc = json.loads(to_json(small()))
    del doc["states"][0]["inputs"]["person"]
    with pytest.raises(InputError, match=r"state 0: inputs must give exactly \['person'\]"):
        from_json(json.dumps(doc))


def test_dot_marks_initial_states_regions_and_goals() -> None:
    dot = to_dot(small())
    assert dot.startswith('digraph "strategy" {\n')
    assert '  s0 [label="0\\n@r1\\ngoal 0", penwidth=2];' in dot
    assert '  s2 [label="2\\n@r1\\nperson\\nradio\\ngoal 1"];' in dot
    assert "  start0 -> s0;" in dot
    assert "  s0 -> s2;" in dot
    assert dot.endswith("}\n")


def test_write_automaton_picks_format_from_suffix_and_writes_atomically(tmp_path: Path) -> None:
    aut = small()
    assert write_automaton(aut, tmp_path / "a.aut").read_text() == to_aut_text(aut)
    assert write_automaton(aut, tmp_path / "a.dot").read_text() == to_dot(aut)
    assert write_automaton(aut, tmp_path / "a.txt", format="json").read_text() == to_json(aut)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.aut", "a.dot", "a.txt"]


def test_unreadable_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cannot read the automaton"):
        read_automaton(tmp_path / "missing.aut")


def test_region_bits_are_written_last_as_ltlmop_does() -> None:
    aut = small()
    shuffled = Automaton(("person",), ("bit0", "radio", "bit1"), aut.states, aut.initial, ENC)
    assert to_aut_text(shuffled).splitlines()[0] == (
        "State 0 with rank 0 -> <person:0, radio:0, bit0:0, bit1:0>"
    )


def test_automaton_that_is_not_utf8_is_refused_at_its_position(tmp_path: Path) -> None:
    bad = tmp_path / "bad.aut"
    bad.write_bytes(b"State 0 with rank 0 -> <fire:0>\n\tWith successors : \xff\n")
    with pytest.raises(InputError, match="not UTF-8") as info:
        read_automaton(bad, env_vars=["fire"])
    assert str(info.value).startswith(f"{bad}:2:")
