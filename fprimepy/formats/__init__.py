"""The file formats, one module each holding its reader and its writer.

Strategy automata: LTLMoP's ``.aut`` (:mod:`.aut`), fprimepy's JSON (:mod:`.strategy_json`) and
Graphviz DOT pictures (:mod:`.dot`, written only); symbolic strategies, BDDs as JSON
(:mod:`.strategy_bdd`); :mod:`.strategy_files` picks one by extension or content.
The layer depends on :mod:`fprimepy.logic` only, so that the solver, the simulator and the
on-board executor read the same files through one module.

Games and specifications, imported by module (so that reading an automaton on board does not load
the grammar): slugs's ``.slugsin`` (:mod:`.slugsin`), the JSON game (:mod:`.json_game`), JTLV's
``.smv``/``.ltl`` pair (:mod:`.jtlv`), LTLMoP's ``.spec`` project file (:mod:`.ltlmop_spec`), and
the one infix LTL grammar they and :mod:`fprimepy.spec` share (:mod:`.infix`,
``ltl_formula.lark``). LTLMoP's ``.regions`` maps are read and written by
:mod:`fprimepy.maps.ltlmop_regions`, next to the map types.
"""

from fprimepy.formats.aut import (
    INITIAL_BY_VALUATION,
    CounterAutState,
    parse_aut_text,
    to_aut_text,
)
from fprimepy.formats.dot import to_dot
from fprimepy.formats.strategy_bdd import from_bdd_json, is_bdd_json, to_bdd_json
from fprimepy.formats.strategy_files import (
    AutomatonFormat,
    read_automaton,
    read_strategy,
    spec_sensors,
    write_automaton,
)
from fprimepy.formats.strategy_json import from_json, to_json

__all__ = (
    "INITIAL_BY_VALUATION",
    "AutomatonFormat",
    "CounterAutState",
    "from_bdd_json",
    "from_json",
    "is_bdd_json",
    "parse_aut_text",
    "read_automaton",
    "read_strategy",
    "spec_sensors",
    "to_aut_text",
    "to_bdd_json",
    "to_dot",
    "to_json",
    "write_automaton",
)
