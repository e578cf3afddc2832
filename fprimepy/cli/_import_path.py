"""``-I/--import-path DIR``: where else the modules a topology names are imported from.

Loading a topology imports the modules its ``class:`` entries name (see the Security page of the
docs): from the installed packages, and from the topology's own folder (a generated deployment's
packages sit beside its ``topology.yaml``). The current directory is not searched unless asked
for, with ``-I .`` (or ``PYTHONPATH``), so that running a topology from an untrusted folder does
not import that folder's modules.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from fprimepy.errors import InputError

__all__ = ("add_import_path_option", "apply_import_paths")


def add_import_path_option(p: argparse.ArgumentParser | Any) -> None:
    p.add_argument(
        "-I",
        "--import-path",
        action="append",
        default=None,
        metavar="DIR",
        help="also import the topology's component modules from DIR (repeatable; the current "
        "directory is searched only with -I .)",
    )


def apply_import_paths(args: argparse.Namespace) -> None:
    """Put the folders of ``-I/--import-path`` first on ``sys.path``, in the order given.

    Raises:
        InputError: for a folder that does not exist.
    """
    folders: list[str] | None = getattr(args, "import_path", None)
    for folder in reversed(folders or ()):
        path = Path(folder)
        if not path.is_dir():
            raise InputError(f"-I/--import-path {folder}: no such folder")
        resolved = str(path.resolve())
        while resolved in sys.path:
            sys.path.remove(resolved)
        sys.path.insert(0, resolved)
