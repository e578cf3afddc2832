"""Whatever the text, compiling it either works or raises InputError: never another exception."""

from __future__ import annotations

import random

import pytest

from fprimepy.errors import InputError
from fprimepy.spec.parser import keywords
from tests.spec.speckit import compile_text
from tests.spec.test_golden import CASES

SENTENCES = [line for text, _ in CASES for line in text.splitlines()]
PIECES = [
    "person",
    "fire",
    "radio",
    "pick_up",
    "carrying",
    "r1",
    "r2",
    "all rooms",
    "any rooms",
    "each rooms",
    "the corresponding rooms",
    "not",
    "and",
    "or",
    "(",
    ")",
    "start of",
    "end of",
    "near r1",
    "between r1 and r2",
    "within 10 of r2",
    "stay there",
    "visit",
    "do",
    "always",
    "you are in",
    "you were sensing",
    "iff",
    "true",
    "false",
    "after each time",
    ",",
    ".",
    "#",
]


def _compiles_or_input_error(text: str) -> None:
    error: InputError | None = None
    try:
        compile_text("Group rooms is r1, r2\n" + text)
    except InputError as exc:
        error = exc
    if error is not None:
        assert error.location is not None and error.location.line is not None, error


@pytest.mark.parametrize("seed", range(4))
def test_random_word_salad(seed: int) -> None:
    rng = random.Random(seed)
    words = sorted(keywords()) + PIECES
    for _ in range(60):
        _compiles_or_input_error(" ".join(rng.choice(words) for _ in range(rng.randint(1, 9))))


@pytest.mark.parametrize("seed", range(4))
def test_mutated_sentences(seed: int) -> None:
    rng = random.Random(100 + seed)
    for _ in range(60):
        words = rng.choice(SENTENCES).split()
        k = rng.randrange(len(words) + 1)
        words[k : k + rng.randint(0, 2)] = [rng.choice(PIECES) for _ in range(rng.randint(0, 3))]
        _compiles_or_input_error(" ".join(words))
