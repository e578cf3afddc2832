"""``docs/language.md`` is checked against the real structured-English front end.

* Every ```` ```english ```` block is a small specification over the reference project of the page
  (its ``# file: reference.yaml (project)`` and ``# file: reference-map.yaml (map)`` blocks): each line
  parses with :func:`fprimepy.spec.parse_sentence`, and the block compiles with
  :func:`fprimepy.spec.compile_path` over the reference project and its real map.
* A block whose first line is ``# error: MESSAGE`` must fail with an :class:`InputError` whose
  message contains MESSAGE; ``# warning: TEXT``: compile, with a warning containing TEXT.
* The ```` ```text ```` block right after an ``english`` block lists the conjuncts the sentences
  become, ``PART FORMULA`` per line, the formula as ``fprimepy spec check --ltl`` writes it: it must
  be exactly what the compiler produces, in order (the generated topology and region constraints
  left out).
* The reference covers the grammar: every sentence rule of ``structured_english.lark`` (the
  alternatives of ``_sentence``, the three kinds of conditional, the five requirements, the three
  kinds of condition segment and the quantified, corresponding and locative atoms), every terminal
  (each keyword and operator), and every tense x kind x negation of the condition phrases appear in
  the examples.
"""

from __future__ import annotations

import functools
import itertools
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import lark
import pytest
import yaml

from fprimepy.errors import InputError
from fprimepy.formats.infix import to_infix
from fprimepy.spec import CompiledSpec, ast, compile_path, parse_sentence
from fprimepy.spec.groups import walk
from fprimepy.spec.parser import spec_lines
from fprimepy.spec.readable import readable
from tests.shared import ROOT

PAGE = ROOT / "docs" / "language.md"
PARTS = ("env_init", "sys_init", "env_safety", "sys_safety", "env_liveness", "sys_liveness")

_FENCE = re.compile(r"^```(\w*)\n(.*?)^```[ \t]*\n?", re.S | re.M)


@dataclass(frozen=True)
class Example:
    """An ``english`` block of the page and the ``text`` block of conjuncts under it (if any)."""

    line: int
    text: str
    conjuncts: str | None
    conjuncts_span: tuple[int, int] | None

    @property
    def expect(self) -> tuple[str, str] | None:
        """``("error" | "warning", text)`` from the block's first line, if it says so."""
        m = re.match(r"#\s*(error|warning):\s*(.*)", self.text.splitlines()[0])
        return (m.group(1), m.group(2).strip()) if m else None

    def __str__(self) -> str:
        return f"docs/language.md:{self.line}"


def examples(page: str) -> list[Example]:
    found = []
    fences = list(_FENCE.finditer(page))
    for i, m in enumerate(fences):
        if m.group(1) != "english":
            continue
        conjuncts, span = None, None
        if i + 1 < len(fences):
            nxt = fences[i + 1]
            if nxt.group(1) == "text" and page[m.end() : nxt.start()].strip() == "":
                conjuncts, span = nxt.group(2), (nxt.start(2), nxt.end(2))
        found.append(Example(page[: m.start()].count("\n") + 1, m.group(2), conjuncts, span))
    return found


def file_blocks(page: str) -> dict[str, str]:
    """The blocks whose first line is ``# file: NAME (KIND)``, by file name."""
    result = {}
    for m in _FENCE.finditer(page):
        head = re.match(r"#\s*file:\s*(\S+)", m.group(2))
        if head:
            result[head.group(1)] = m.group(2)
    return result


TEXT = PAGE.read_text(encoding="utf-8")
EXAMPLES = examples(TEXT)


class Reference:
    """The page's reference project in a folder; compiles a block of sentences over it."""

    def __init__(self, folder: Path, page: str) -> None:
        files = file_blocks(page)
        self.folder = folder
        self.project = yaml.safe_load(files["reference.yaml"])
        (folder / "reference-map.yaml").write_text(files["reference-map.yaml"], encoding="utf-8")

    def compile(self, sentences: str) -> CompiledSpec:
        (self.folder / "reference.txt").write_text(sentences, encoding="utf-8")
        project = {**self.project, "specification": "reference.txt"}
        path = self.folder / "reference.yaml"
        path.write_text(yaml.safe_dump(project, sort_keys=False), encoding="utf-8")
        return compile_path(path)


def conjunct_lines(compiled: CompiledSpec) -> list[str]:
    """``PART FORMULA`` for every conjunct of the user's sentences, in order."""
    return [
        f"{part:<13}{to_infix(readable(formula, compiled.regions))}"
        for info in compiled.sentences
        for part, formula in info.conjuncts
    ]


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Reference:
    return Reference(tmp_path_factory.mktemp("reference"), TEXT)


def test_the_page_has_examples_of_every_kind() -> None:
    assert len(EXAMPLES) > 80
    assert sum(e.expect is not None and e.expect[0] == "error" for e in EXAMPLES) >= 10
    assert sum(e.conjuncts is not None for e in EXAMPLES) > 70


@pytest.mark.parametrize("example", EXAMPLES, ids=str)
def test_every_line_parses(example: Example) -> None:
    for sl in spec_lines(example.text, example.line + 1):
        parse_sentence(sl.text, sl.line, str(PAGE))


@pytest.mark.parametrize("example", EXAMPLES, ids=str)
def test_the_example_compiles_to_the_conjuncts_shown(
    example: Example, reference: Reference
) -> None:
    expect = example.expect
    if expect is not None and expect[0] == "error":
        with pytest.raises(InputError) as info:
            reference.compile(example.text)
        assert expect[1] in info.value.message, info.value.context()
        return
    compiled = reference.compile(example.text)
    if expect is not None:
        assert any(expect[1] in w for w in compiled.warnings), compiled.warnings
    assert example.conjuncts is not None, f"{example}: no ```text block of conjuncts under it"
    shown = [" ".join(line.split(None, 1)) for line in example.conjuncts.splitlines() if line]
    made = [" ".join(line.split(None, 1)) for line in conjunct_lines(compiled)]
    assert shown == made


# ----------------------------------------------------------------------------- grammar coverage


@functools.cache
def _grammar() -> lark.Lark:
    source = resources.files("fprimepy.spec").joinpath("structured_english.lark").read_text()
    return lark.Lark(source, parser="earley", lexer="basic", keep_all_tokens=True)


def _sentence_rules() -> set[str]:
    """The sentence forms of the grammar, by the names their parse trees carry."""
    rules = _grammar().rules

    def expansions(origin: str) -> list[lark.grammar.Rule]:
        return [r for r in rules if r.origin.name == origin]

    forms: set[str] = set()
    for r in expansions("_sentence"):
        (symbol,) = r.expansion
        if symbol.name == "conditional":
            forms |= {str(c.alias) for c in expansions("conditional")}
        else:
            forms.add(symbol.name)
    forms |= {r.expansion[0].name for r in expansions("requirement")}
    forms |= {"bare", "tensed", "edge"}  # the segments of a condition
    for r in expansions("atom"):
        name = str(r.alias or r.expansion[0].name)
        if name in ("quantified", "corresponding"):
            forms.add(name)
        if name == "locative":
            forms |= {str(x.alias or "locative") for x in expansions("locative")}
    return forms


def _trees() -> list[lark.Tree[lark.Token]]:
    return [_grammar().parse(sl.text) for e in EXAMPLES for sl in spec_lines(e.text, e.line + 1)]


def test_the_grammar_has_the_sentence_forms_this_test_knows() -> None:
    forms = _sentence_rules()
    assert {"env_init", "sys_init", "if_then", "unless", "iff", "memory", "toggle"} <= forms
    assert {"safety", "liveness", "stay", "go_and_stay", "at_least_once"} <= forms
    assert {"near", "within", "between", "quantified", "corresponding"} <= forms


def test_every_sentence_rule_has_an_example() -> None:
    used = {t.data for tree in _trees() for t in tree.iter_subtrees()}
    missing = sorted(_sentence_rules() - used)
    assert missing == [], f"sentence forms without an example in docs/language.md: {missing}"


def test_every_keyword_and_operator_has_an_example() -> None:
    grammar = _grammar()
    ignored = set(grammar.ignore_tokens)
    terminals = {t.name: t.pattern.value for t in grammar.terminals if t.name not in ignored}
    used = {tok.type for tree in _trees() for tok in tree.scan_values(lambda v: True)}
    missing = sorted(
        f"{name} ({pattern})" for name, pattern in terminals.items() if name not in used
    )
    assert missing == [], f"terminals without an example in docs/language.md: {missing}"


def test_every_kind_of_condition_phrase_has_an_example() -> None:
    seen = set()
    for e in EXAMPLES:
        for sl in spec_lines(e.text, e.line + 1):
            for node in walk(parse_sentence(sl.text, sl.line)):
                if isinstance(node, ast.Tensed) and node.tense != "bare":
                    seen.add((node.tense, node.kind, node.negated))
    wanted = set(
        itertools.product(("present", "past"), ("region", "sensor", "action"), (False, True))
    )
    assert sorted(wanted - seen) == []


def test_a_renamed_sentence_form_would_fail() -> None:
    # what the tests above rely on: a sentence outside the grammar does not parse
    with pytest.raises(InputError):
        parse_sentence("Always eventually visit r1")
