"""Does a set of valuations contain every valuation a formula allows?

The formula reads only a few variables ``M`` (and maybe a few more ``E`` it quantifies over);
the other variables ``F`` are free. Rather than enumerating all ``2^(|M| + |F|)`` valuations,
enumerate the ``2^|M|`` assignments of ``M``, and for each allowed one count the distinct ``F``
parts present: coverage is complete when the count is ``2^|F|``. This scales to games with many
free inputs.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass

from fprimepy.logic.types import Valuation, VarName

__all__ = ("Missing", "TooMany", "admitted", "missing_among", "missing_valuations")


@dataclass(frozen=True)
class TooMany:
    """The enumeration would exceed the limit: ``2^bits`` assignments."""

    bits: int


@dataclass(frozen=True)
class Missing:
    """Allowed valuations that are not present: up to a few examples, and how many there are."""

    examples: tuple[dict[VarName, bool], ...]
    count: int


def _assignments(names: Sequence[VarName]) -> Iterator[dict[VarName, bool]]:
    for bits in itertools.product((False, True), repeat=len(names)):
        yield dict(zip(names, bits, strict=True))


def admitted(
    allowed: Callable[[Mapping[VarName, bool]], bool],
    read: Sequence[VarName],
    quantified: Sequence[VarName],
) -> list[dict[VarName, bool]]:
    """The valuations ``a`` of ``read`` with ``allowed(a | e)`` for some valuation ``e`` of
    ``quantified`` (``2^(|read| + |quantified|)`` calls at most)."""
    return [a for a in _assignments(read) if any(allowed(a | e) for e in _assignments(quantified))]


def missing_among(
    wanted: Iterable[dict[VarName, bool]],
    read: Sequence[VarName],
    free: Sequence[VarName],
    present: Iterable[Valuation],
    *,
    examples: int = 3,
) -> Missing:
    """The valuations ``a | f`` (``a`` in ``wanted``, ``f`` any valuation of ``free``) that no
    ``present`` valuation matches."""
    groups: dict[tuple[bool, ...], set[tuple[bool, ...]]] = {}
    for v in present:
        key = tuple(v[n] for n in read)
        groups.setdefault(key, set()).add(tuple(v[n] for n in free))
    want = 2 ** len(free)
    found: list[dict[VarName, bool]] = []
    count = 0
    for a in wanted:
        have = groups.get(tuple(a[n] for n in read), set())
        if len(have) >= want:
            continue
        count += want - len(have)
        if len(found) < examples:
            for rest in itertools.product((False, True), repeat=len(free)):
                if rest not in have:
                    found.append(a | dict(zip(free, rest, strict=True)))
                    break
    return Missing(tuple(found), count)


def missing_valuations(
    allowed: Callable[[Mapping[VarName, bool]], bool],
    read: Sequence[VarName],
    quantified: Sequence[VarName],
    free: Sequence[VarName],
    present: Iterable[Valuation],
    *,
    limit: int,
    examples: int = 3,
) -> Missing | TooMany:
    """The valuations over ``read + free`` that ``allowed`` admits and ``present`` lacks.

    A valuation ``a`` of ``read`` is admitted when ``allowed(a | e)`` holds for some valuation ``e``
    of ``quantified``. ``present`` valuations give values to at least ``read + free``.
    """
    bits = len(read) + len(quantified)
    if 2**bits > limit:
        return TooMany(bits)
    wanted = admitted(allowed, read, quantified)
    return missing_among(wanted, read, free, present, examples=examples)
