"""FPP export: a topology as flat, classic FPP with explicit ids and opcodes, checked by the real
``fpp-check``, and F Prime's JSON dictionary made from it by the real ``fpp-to-dict``.

::

    from fprimepy.fpp import export_topology, fpp_check, fpp_dictionary
    export = export_topology(load_topology("topologies/ref.yaml"))
    export.write("build/fpp")
    assert fpp_check("build/fpp", export.fpp_paths).ok
    dictionary = fpp_dictionary(export)
"""

from fprimepy.fpp.dictionary import fpp_dictionary, write_dictionary
from fprimepy.fpp.export import FppExport, FppFile, export_topology
from fprimepy.fpp.names import KEYWORDS, ident
from fprimepy.fpp.tools import FppDiagnostic, FppResult, find_tool, fpp_check, run_tool

__all__ = (
    "KEYWORDS",
    "FppDiagnostic",
    "FppExport",
    "FppFile",
    "FppResult",
    "export_topology",
    "find_tool",
    "fpp_check",
    "fpp_dictionary",
    "ident",
    "run_tool",
    "write_dictionary",
)
