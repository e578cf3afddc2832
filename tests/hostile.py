"""Hostile inputs shared by the tests of issue #14 (standard library only)."""

from __future__ import annotations

__all__ = ("BILLION_LAUGHS",)

#: nine lists of nine aliases of the list before: 9**9 (387 million) strings once expanded
BILLION_LAUGHS = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
    f"{n}: &{n} [{', '.join([f'*{p}'] * 9)}]\n" for p, n in zip("abcdefgh", "bcdefghi", strict=True)
)
