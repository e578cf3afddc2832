"""The specification front end: structured English, raw LTL and GR(1) YAML to a GR(1) game.

``compile_path("specs/rescap/rescap.yaml").game`` is the usual entry point. Inputs: LTLMoP
``.spec`` projects, native YAML projects, GR(1) YAML files (:func:`load_project`). Outputs: a
:class:`~fprimepy.logic.GR1Game` whose conjuncts name the sentences they came from, and its
``.slugsin``, JTLV ``.smv``/``.ltl`` and JSON forms.
"""

from fprimepy.spec.compile import CompiledSpec, SentenceInfo, compile_path, compile_project
from fprimepy.spec.parser import parse_sentence, parse_structured
from fprimepy.spec.project import Action, Options, Project, load_project, project_to_yaml

__all__ = (
    "Action",
    "CompiledSpec",
    "Options",
    "Project",
    "SentenceInfo",
    "compile_path",
    "compile_project",
    "load_project",
    "parse_sentence",
    "parse_structured",
    "project_to_yaml",
)
