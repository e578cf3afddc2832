"""F Prime's JSON dictionary of an export, made by the real ``fpp-to-dict``.

``fpp-to-dict`` 3.4.0 writes a dictionary only for a ``deployment topology`` (for a plain
``topology`` it exits 0 and writes nothing), so the export is written to a scratch folder with its
topology as a deployment topology, and the tool runs there. Instances are top-level FPP symbols,
so names are ``instance.NAME``, as the runtime and fprime-gds show them; ids and opcodes are the
instance's base id plus the explicit relative ids of the export.

One naming difference is FPP's to make: it names a parameter's commands ``<NAME IN UPPER
CASE>_PRM_SET`` / ``_PRM_SAVE``, where the runtime keeps the parameter's spelling; the two agree
for upper-case parameter names (every parameter in fprimepy's components). Opcodes always agree.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any

from fprimepy.errors import RuntimeFault
from fprimepy.files import write_atomic
from fprimepy.fpp.export import FppExport
from fprimepy.fpp.tools import run_tool
from fprimepy.version import VERSION

__all__ = ("FRAMEWORK_VERSION", "PROJECT_VERSION", "fpp_dictionary", "write_dictionary")

FRAMEWORK_VERSION = "4.1.0"
PROJECT_VERSION = VERSION


def fpp_dictionary(
    export: FppExport,
    *,
    framework_version: str = FRAMEWORK_VERSION,
    project_version: str = PROJECT_VERSION,
) -> dict[str, Any]:
    """The JSON dictionary ``fpp-to-dict`` makes of ``export``.

    Raises:
        RuntimeFault: if ``fpp-to-dict`` fails or writes no dictionary.
    """
    with tempfile.TemporaryDirectory(prefix="fprimepy-fpp-dict-") as tmp:
        root = Path(tmp)
        src, out = root / "fpp", root / "dict"
        src.mkdir()
        out.mkdir()
        export.write_into(src, deployment=True)
        args = ["-d", str(out), "-f", framework_version, "-p", project_version]
        result = run_tool("fpp-to-dict", [*args, *export.fpp_paths], src)
        if not result.ok:
            first = result.diagnostics[0] if result.diagnostics else result.stderr.strip()
            raise RuntimeFault(f"fpp-to-dict failed on the export of {export.topology}: {first}")
        written = sorted(out.glob("*.json"))
        if not written:
            raise RuntimeFault(f"fpp-to-dict wrote no dictionary for {export.topology}")
        data: dict[str, Any] = json.loads(written[0].read_text(encoding="utf-8"))
        return data


def write_dictionary(data: dict[str, Any], path: Path | str) -> Path:
    """Write a JSON dictionary atomically (a temporary sibling, then renamed)."""
    return write_atomic(path, json.dumps(data, indent=2) + "\n")
