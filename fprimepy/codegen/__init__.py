"""The mission generator: specification -> strategy -> components and topology (and FPP export)."""

from fprimepy.codegen.generate import GenerationResult, Mode, UnrealizableSpec, clean, generate
from fprimepy.codegen.team import generate_team, is_team_file, load_team
from fprimepy.formats.manifest import MANIFEST, Manifest, MissionEntry

__all__ = (
    "MANIFEST",
    "GenerationResult",
    "Manifest",
    "MissionEntry",
    "Mode",
    "UnrealizableSpec",
    "clean",
    "generate",
    "generate_team",
    "is_team_file",
    "load_team",
)
