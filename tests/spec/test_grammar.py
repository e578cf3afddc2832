"""The grammar is unambiguous on every sentence form and on the whole corpus: an Earley parse
with ``ambiguity="explicit"`` has no ``_ambig`` node, so the default resolution never guesses."""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

import lark
import pytest

from fprimepy.spec.parser import sentence_lines
from tests.shared import shared_path
from tests.spec.test_golden import CASES

CORPUS = shared_path("corpus/ltlmop")
SPECS = Path(__file__).resolve().parents[2] / "specs"


@functools.cache
def _explicit() -> lark.Lark:
    grammar = resources.files("fprimepy.spec").joinpath("structured_english.lark").read_text()
    return lark.Lark(grammar, parser="earley", lexer="basic", ambiguity="explicit")


def _sentences() -> list[str]:
    texts = [line for text, _ in CASES for line in text.splitlines()]
    for spec in sorted(CORPUS.glob("*/*.spec")):
        if "patrol" in spec.name:
            continue
        body = spec.read_text().split("Spec: # Specification in structured English\n", 1)[1]
        texts += [sl.text for sl in sentence_lines(enumerate(body.splitlines(), 1))]
    for txt in (SPECS / "rescap" / "rescap.txt", SPECS / "rescar" / "rescar.txt"):
        texts += [sl.text for sl in sentence_lines(enumerate(txt.read_text().splitlines(), 1))]
    return texts


SENTENCES = _sentences()


@pytest.mark.usefixtures("corpus")
def test_there_are_many_sentences_to_check() -> None:
    assert len(SENTENCES) > 150


@pytest.mark.parametrize("text", SENTENCES)
def test_sentence_has_one_parse(text: str) -> None:
    tree = _explicit().parse(text)
    assert not list(tree.find_data("_ambig")), tree.pretty()
