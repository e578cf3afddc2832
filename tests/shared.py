"""Where the shared data is: ``../shared`` beside the checkout, or ``$FPRIMEPY_SHARED``.

The one lookup of the tests and of the benchmarks (``tools/bench``), so that a clone at any path
finds its corpus and no test names a path of one machine. When the folder is absent, a test that
needs it is skipped with a reason saying what is missing and where it was looked for; in CI
(``CI=true``) that is a failure instead, so a CI without its corpus cannot pass by skipping.

This module imports nothing but the standard library (pytest only inside :func:`need`), so that
the benchmarks can use it outside pytest.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ("ROOT", "need", "shared_folder", "shared_glob", "shared_path", "where")

#: the checkout
ROOT = Path(__file__).resolve().parents[1]

#: what a path inside the shared folder starts with when the folder is absent
_ABSENT = Path("<no shared folder>")


def shared_folder() -> Path | None:
    """``../shared`` beside the checkout, or ``$FPRIMEPY_SHARED``; ``None`` when absent."""
    given = os.environ.get("FPRIMEPY_SHARED")
    folder = Path(given) if given else ROOT.parent / "shared"
    return folder if folder.is_dir() else None


def where() -> str:
    """Where :func:`shared_folder` looks, for messages."""
    given = os.environ.get("FPRIMEPY_SHARED")
    if given:
        return f"$FPRIMEPY_SHARED = {given}"
    return f"../shared beside the checkout ({ROOT.parent / 'shared'}) or $FPRIMEPY_SHARED"


def shared_path(*parts: str) -> Path:
    """``parts`` inside the shared folder (a path that does not exist when the folder is absent).

    For module-level constants: reading it needs :func:`need` (or the ``corpus`` fixture) first.
    """
    return (shared_folder() or _ABSENT).joinpath(*parts)


def shared_glob(folder: str, pattern: str) -> list[Path]:
    """The files of ``folder`` (inside the shared folder) matching ``pattern``, sorted.

    When the shared folder is absent this is one placeholder path (not an empty list), so that a
    test parametrized over it still runs once and :func:`need` skips it (or, in CI, fails it)
    with a reason, instead of pytest's silent "got empty parameter set".
    """
    base = shared_folder()
    if base is None:
        return [_ABSENT / folder / pattern]
    return sorted((base / folder).glob(pattern))


def need(*parts: str) -> Path:
    """The shared folder, once ``parts`` (paths inside it) all exist; otherwise skip (CI: fail).

    The reason names what is missing and where the folder was looked for.
    """
    import pytest

    base = shared_folder()
    if base is None:
        wanted = ", ".join(parts) or "the shared folder"
        message = f"{wanted}: the shared folder is absent (looked for {where()})"
    else:
        missing = [p for p in parts if not (base / p).exists()]
        if not missing:
            return base
        message = f"{', '.join(missing)} absent from the shared folder {base}"
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI needs the shared corpus: {message}", pytrace=False)
    pytest.skip(message)
