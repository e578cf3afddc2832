"""The specification front end: structured English, raw LTL and GR(1) YAML to a GR(1) game.

``compile_path("specs/rescap/rescap.yaml").game`` is the usual entry point. Inputs: LTLMoP
``.spec`` projects, native YAML projects, GR(1) YAML files (:func:`load_project`). Outputs: a
:class:`~fprimepy.logic.GR1Game` whose conjuncts name the sentences they came from, and its
``.slugsin``, JTLV ``.smv``/``.ltl`` and JSON forms.
"""

from fprimepy.formats.json_game import game_to_json
from fprimepy.formats.jtlv import game_to_ltl, game_to_smv, write_jtlv
from fprimepy.formats.slugsin import game_to_slugsin, write_slugsin
from fprimepy.spec.compile import compile_path, compile_project, lower_project
from fprimepy.spec.loading import load_project
from fprimepy.spec.parser import parse_sentence, parse_structured
from fprimepy.spec.project import (
    Action,
    Options,
    Project,
    SourceText,
    project_to_yaml,
)
from fprimepy.spec.regions import Regions, make_encoding
from fprimepy.spec.results import CompiledSpec, SentenceInfo

__all__ = (
    "Action",
    "CompiledSpec",
    "Options",
    "Project",
    "Regions",
    "SentenceInfo",
    "SourceText",
    "compile_path",
    "compile_project",
    "game_to_json",
    "game_to_ltl",
    "game_to_slugsin",
    "game_to_smv",
    "load_project",
    "lower_project",
    "make_encoding",
    "parse_sentence",
    "parse_structured",
    "project_to_yaml",
    "write_jtlv",
    "write_slugsin",
)
