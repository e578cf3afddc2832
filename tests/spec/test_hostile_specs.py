"""Specifications that used to end in a traceback: each is now an InputError at its place (issue #14,
item 5), and ``spec check`` accepts only what ``synth`` can handle."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from fprimepy.cli import main
from fprimepy.errors import InputError, Location
from fprimepy.logic.formula import And, Formula, Not, Or, Var
from fprimepy.spec import compile_path
from fprimepy.verify.evaluator import compile_conjunction, compile_formula, mentioned
from tests.spec.speckit import compile_text

HEAD = "Env starts with false\nRobot starts in r1 with false\n"
#: the stated limits (fprimepy.logic.formula.MAX_NESTING, fprimepy.spec.groups.MAX_EXPANSION)
MAX_NESTING = 100
MAX_EXPANSION = 10_000


def _alternating(depth: int, inner: str = "r1") -> str:
    """``(r1 or (r1 and (r1 or ...)))``, ``depth`` operators deep, true in r1."""
    text = inner
    for i in range(depth):
        text = f"(r1 {'or' if i % 2 == 0 else 'and'} {text})"
    return text


def _error(text: str) -> InputError:
    with pytest.raises(InputError) as info:
        compile_text(text, file="s.txt")
    return info.value


def test_600_nots_are_refused_where_the_101st_is() -> None:
    error = _error("Always " + "not " * 600 + "r1\n")
    assert error.location == Location("s.txt", 1, len("Always ") + 4 * MAX_NESTING + 1)
    assert f"nested more than {MAX_NESTING} levels deep" in error.message


def test_and_or_alternating_400_deep_is_refused() -> None:
    error = _error("Always " + _alternating(400) + "\n")
    assert error.location is not None and error.location.line == 1
    assert "parentheses nested more than 100 levels deep" in error.message
    assert len(error.context().splitlines()[1]) <= 110  # the 6 KB line is shown around the caret


def test_a_sentence_nested_to_the_limit_compiles() -> None:
    compiled = compile_text(HEAD + "Always " + _alternating(MAX_NESTING) + "\n")
    assert compiled.game.sys_safety
    assert "nested" in _error("Always " + _alternating(MAX_NESTING + 1) + "\n").message


def test_spec_check_and_synth_agree_on_the_deepest_sentence(
    make_project: Callable[[str], Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    deep = make_project(HEAD + "Always " + _alternating(MAX_NESTING) + "\nVisit r1\n")
    assert main(["spec", "check", str(deep)]) == 0
    assert main(["synth", str(deep), "-o", str(tmp_path / "deep.aut")]) == 0
    assert "OK: the strategy satisfies the specification" in capsys.readouterr().out
    # depth 199 passed `spec check`, then `synth` died in the verifier with a MemoryError
    deeper = make_project(HEAD + "Always " + _alternating(199) + "\n")
    assert main(["spec", "check", str(deeper)]) == 2
    assert main(["synth", str(deeper), "-o", str(tmp_path / "deeper.aut")]) == 2
    assert "nested more than 100 levels deep" in capsys.readouterr().err


def _deep(depth: int) -> Formula:
    f: Formula = Var("a")
    for i in range(depth):
        f = Or((Var("b"), f)) if i % 2 else And((Var("a"), Not(f) if i % 7 == 0 else f))
    return f


def _value(depth: int, a: bool, b: bool) -> bool:
    value = a
    for i in range(depth):
        value = (b or value) if i % 2 else (a and ((not value) if i % 7 == 0 else value))
    return value


@pytest.mark.parametrize("depth", [199, 1000, 5000])
def test_the_verifier_compiles_a_formula_of_any_depth(depth: int) -> None:
    f = _deep(depth)
    ev = compile_formula(f)
    conj = compile_conjunction([f, Var("a")])
    for a in (False, True):
        for b in (False, True):
            assert ev({"a": a, "b": b}, {}) == _value(depth, a, b)
            assert conj({"a": a, "b": b}, {}) == (_value(depth, a, b) and a)
    assert mentioned(f) == ({"a", "b"}, set())


def test_cyclic_groups_are_reported_with_the_cycle() -> None:
    error = _error("Group g1 is g2\nGroup g2 is g1\nVisit all g1\n")
    assert error.message == "group 'g2' contains itself: g2 -> g1 -> g2"
    assert error.location == Location("s.txt", 1, 13)
    assert "contains itself: g -> g" in _error("Group g is r1, g\nVisit any g\n").message


def test_a_long_chain_of_groups_is_expanded_without_recursion() -> None:
    chain = "".join(f"Group g{i} is g{i + 1}, r1\n" for i in range(1500))
    # the chain is followed to its end (it used to be a RecursionError), then refused: a group
    # is not a proposition
    error = _error(HEAD + chain + "Group g1500 is r2\nVisit any g0\n")
    assert error.message == "'g1' is a group: write 'any g1' or 'all g1'"


def test_quantifiers_that_multiply_past_the_limit_are_refused() -> None:
    error = _error("Group g is r1, r2, r3, r4, r5\nVisit " + " and ".join(["all g"] * 10) + "\n")
    assert f"more than {MAX_EXPANSION} sentences" in error.message
    assert error.location == Location("s.txt", 2, 1)


def test_a_project_whose_key_is_not_a_name_is_an_input_error(tmp_path: Path) -> None:
    path = tmp_path / "p.yaml"
    path.write_text("1: 2\nnamex: x\n")
    with pytest.raises(InputError, match="a key of a project file is a name") as info:
        compile_path(path)
    assert info.value.location == Location(str(path), 1, 1)
    path.write_text("name: p\noptions: {1: 2, parser: structured}\n")
    with pytest.raises(InputError, match="unknown option 1"):
        compile_path(path)


@pytest.mark.parametrize(
    ("data", "where", "what"),
    [
        (b"Env starts with false\nVisit r1 \xff\n", (2, 10), "not UTF-8 text: byte 0xff"),
        (b"Env starts with false\nVisit r\x001\n", (2, 8), "control character U+0000 (NUL)"),
    ],
)
def test_bad_bytes_in_a_sentence_file_are_positioned(
    make_project: Callable[[str], Path], data: bytes, where: tuple[int, int], what: str
) -> None:
    path = make_project("")
    (path.parent / "spec.txt").write_bytes(data)
    with pytest.raises(InputError) as info:
        compile_path(path)
    assert info.value.location == Location(str(path.parent / "spec.txt"), *where)
    assert what in info.value.message


def test_bad_bytes_in_an_ltlmop_spec_are_positioned(tmp_path: Path) -> None:
    path = tmp_path / "bad.spec"
    path.write_bytes(b"Spec: # structured English\nEnv starts with false \xfe\n")
    with pytest.raises(InputError, match="byte 0xfe") as info:
        compile_path(path)
    assert info.value.location == Location(str(path), 2, 23)


def test_a_regions_file_without_regions_names_a_line(tmp_path: Path) -> None:
    from fprimepy.maps.ltlmop_regions import parse_regions

    with pytest.raises(InputError, match="no Regions section") as info:
        parse_regions("Background: # image\nNone\n", "m.regions")
    assert info.value.location == Location("m.regions", 2)
    with pytest.raises(InputError, match="Regions is not valid JSON: nested more than 100"):
        parse_regions("Regions:\n" + "[" * 5000 + "\n", "m.regions")


def test_the_limits_are_the_stated_ones() -> None:
    from fprimepy.logic.formula import MAX_NESTING as nesting
    from fprimepy.spec.groups import MAX_EXPANSION as expansion

    assert (nesting, expansion) == (MAX_NESTING, MAX_EXPANSION)
