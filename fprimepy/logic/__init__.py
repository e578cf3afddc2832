"""The logic shared by the specification front end and the synthesizer.

Formulas (:mod:`fprimepy.logic.formula`), the GR(1) game (:mod:`fprimepy.logic.game`), explicit
strategy automata (:mod:`fprimepy.logic.automaton`), symbolic ones run on BDDs
(:mod:`fprimepy.logic.symbolic_automaton`) and the region names of a map's pieces
(:mod:`fprimepy.logic.places`). This package depends on nothing else in fprimepy.
"""

from fprimepy.logic.automaton import Automaton, AutState, CounterAutState
from fprimepy.logic.formula import (
    FALSE,
    TRUE,
    And,
    Const,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
    conj,
    disj,
)
from fprimepy.logic.game import Conjunct, GR1Game, Origin, RegionEncoding
from fprimepy.logic.places import PlaceNames, region_label
from fprimepy.logic.symbolic_automaton import Strategy, SymbolicAutomaton
from fprimepy.logic.types import Valuation, VarName

__all__ = (
    "FALSE",
    "TRUE",
    "And",
    "AutState",
    "Automaton",
    "Conjunct",
    "Const",
    "CounterAutState",
    "Formula",
    "GR1Game",
    "Iff",
    "Implies",
    "Next",
    "Not",
    "Or",
    "Origin",
    "PlaceNames",
    "RegionEncoding",
    "Strategy",
    "SymbolicAutomaton",
    "Valuation",
    "Var",
    "VarName",
    "conj",
    "disj",
    "region_label",
)
