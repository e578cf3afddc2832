"""Strategy automaton files: LTLMoP's ``.aut``, fprimepy's JSON, and Graphviz DOT pictures."""

from fprimepy.synth.formats.aut import (
    INITIAL_BY_VALUATION,
    CounterAutState,
    parse_aut_text,
    to_aut_text,
)
from fprimepy.synth.formats.dot import to_dot
from fprimepy.synth.formats.files import (
    AutomatonFormat,
    read_automaton,
    spec_sensors,
    write_automaton,
)
from fprimepy.synth.formats.json_format import from_json, to_json

__all__ = (
    "INITIAL_BY_VALUATION",
    "AutomatonFormat",
    "CounterAutState",
    "from_json",
    "parse_aut_text",
    "read_automaton",
    "spec_sensors",
    "to_aut_text",
    "to_dot",
    "to_json",
    "write_automaton",
)
