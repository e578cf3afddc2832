"""FPP identifiers and literals: reserved words escaped with ``$``, strings quoted, annotations.

FPP reserves the words below (spec ``Lexical-Elements.adoc``); an identifier equal to one of them
is written ``$word`` and still means ``word`` (``fpp-to-dict`` writes ``word``), so a Python name
``type`` becomes ``$type`` in FPP and ``type`` in the dictionary, exactly as the runtime calls it.
``deployment`` and ``system`` are escaped too: newer FPP made them keywords.
"""

from __future__ import annotations

import re

from fprimepy.errors import InputError

__all__ = ("KEYWORDS", "annotation", "ident", "qualified", "string_literal")

_RESERVED = """
    F32 F64 I16 I32 I64 I8 U16 U32 U64 U8 action active activity always array assert async at
    base block bool change choice command component connections constant container cpu default
    diagnostic dictionary do drop else enter entry enum event every exit external false fatal
    format get group guard guarded health high hook id if import include initial input instance
    interface internal locate low machine match module omit on opcode orange output packet packets
    param passive phase port priority product queue queued record recv red ref reg request resp
    save send serial set severity signal size sizeof stack state string struct sync telemetry text
    throttle time topology true type unmatched update warning with yellow deployment system
"""
KEYWORDS: frozenset[str] = frozenset(_RESERVED.split())

_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def ident(name: str, what: str = "name") -> str:
    """``name`` as an FPP identifier: ``$name`` if it is a reserved word.

    Raises:
        InputError: if ``name`` is not an ASCII identifier (FPP has no way to write it).
    """
    if not _IDENTIFIER.match(name):
        raise InputError(f"{what} {name!r} is not an FPP identifier (letters, digits, '_')")
    return f"${name}" if name in KEYWORDS else name


def qualified(parts: tuple[str, ...] | list[str], what: str = "name") -> str:
    """A qualified FPP name, each part escaped: ``("components", "state", "X")`` -> ``components.$state.X``."""
    return ".".join(ident(p, what) for p in parts)


def string_literal(text: str) -> str:
    """``text`` as a one-line FPP string literal (``"`` and ``\\`` escaped, newlines as spaces)."""
    flat = " ".join(text.splitlines()) if "\n" in text else text
    return '"' + flat.replace("\\", "\\\\").replace('"', '\\"') + '"'


def annotation(text: str, indent: str = "") -> list[str]:
    """``text`` as FPP pre-annotation lines (``@ ...``), one per line of text; none if empty."""
    return (
        [f"{indent}@ {line}".rstrip() for line in text.strip().splitlines()] if text.strip() else []
    )
