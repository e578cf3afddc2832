"""The one infix grammar (``fprimepy/formats/ltl_formula.lark``): precedence, errors, round trips."""

from __future__ import annotations

import random

import pytest

from fprimepy.errors import InputError, Location
from fprimepy.formats.infix import names_resolver, parse_infix, parse_ltl, to_infix
from fprimepy.logic.formula import (
    FALSE,
    MAX_NESTING,
    TRUE,
    And,
    Formula,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
)

a, b, c, d = Var("a"), Var("b"), Var("c"), Var("d")


def test_infix_precedence_not_and_or_implies_iff() -> None:
    f = parse_infix("!a & b | c -> a <-> b", {"a", "b", "c"})
    assert f == Iff(Implies(Or((And((Not(a), b)), c)), a), b)


def test_infix_implication_is_right_associative_and_next_works() -> None:
    f = parse_infix("a -> b -> next(a)", {"a", "b"})
    assert f == Implies(a, Implies(b, Next(a)))


def test_infix_unknown_variable_suggests_closest_name() -> None:
    with pytest.raises(InputError, match="did you mean 'blocked_0'"):
        parse_infix("blocked_O'", {"blocked_0", "x"})


def test_xor_binds_between_and_and_or() -> None:
    assert parse_infix("a & b ^ c | d") == Or((Not(Iff(And((a, b)), c)), d))
    assert parse_infix("a ^ b ^ c") == Not(Iff(Not(Iff(a, b)), c))


def test_iff_is_left_associative_and_chains_stay_flat() -> None:
    assert parse_infix("a <-> b <-> c") == Iff(Iff(a, b), c)
    assert parse_infix("a & b & c") == And((a, b, c))
    assert parse_infix("(a & b) & c") == And((And((a, b)), c))
    assert parse_infix("a | FALSE") == Or((a, FALSE))


def test_names_may_carry_indices_and_dots() -> None:
    f = parse_infix("hmaster[0] & e.x' -> next(y)")
    assert f == Implies(And((Var("hmaster[0]"), Next(Var("e.x")))), Next(Var("y")))


def test_the_alternative_spellings() -> None:
    assert parse_infix("~a && b || c => d <=> true") == parse_infix("!a & b | c -> d <-> TRUE")


def test_gr1_conjuncts_by_kind() -> None:
    assert parse_ltl("[]a & []<>b & c & (d | a)") == [
        ("safety", a),
        ("liveness", b),
        ("init", c),
        ("init", Or((d, a))),
    ]
    assert parse_ltl("a -> b", default="safety") == [("safety", Implies(a, b))]


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("a & ", "f.ltl:3:8", "the formula ends too early"),
        ("a & ) b", "f.ltl:3:9", "cannot parse the formula here (') b'...)"),
        ("a & <>b", "f.ltl:3:9", "'<>' alone is not GR(1)"),
        ("a -> []b", "f.ltl:3:10", "may only be applied to a whole conjunct"),
        ("a & zz", "f.ltl:3:9", "unknown variable 'zz'"),
    ],
)
def test_errors_point_into_the_file(text: str, where: str, message: str) -> None:
    with pytest.raises(InputError) as info:
        parse_ltl(text, file="f.ltl", line=3, column=5, resolve=names_resolver({"a", "b"}))
    assert str(info.value).startswith(f"{where}: ")
    assert message in info.value.message


def test_errors_of_a_later_line_of_a_multi_line_text() -> None:
    with pytest.raises(InputError) as info:
        parse_ltl("a &\n  bb", file="f.ltl", line=10, column=5, resolve=names_resolver({"a"}))
    assert str(info.value) == "f.ltl:11:3: unknown variable 'bb'"
    assert info.value.context().endswith("  bb\n  ^")


def test_a_plain_formula_has_no_temporal_operator() -> None:
    with pytest.raises(InputError, match="no temporal operator") as info:
        parse_infix("a & []b", file="g.json", line=4, column=7)
    assert str(info.value).startswith("g.json:4:11:")
    assert info.value.context().endswith("      a & []b\n          ^")


# --------------------------------------------------------------------------- round trips

WRITTEN: list[Formula] = [
    a,
    Next(a),
    TRUE,
    FALSE,
    Not(And((a, b))),
    And((a, Not(b), Next(c))),
    And((And((a, b)), c)),
    Or((a, And((b, c)), Or((c, d)))),
    Implies(a, Implies(b, c)),
    Implies(Implies(a, b), c),
    Iff(Iff(a, b), c),
    Iff(a, Iff(b, c)),
    Not(Iff(a, Next(b))),
    Implies(Or((a, b)), Iff(Next(a), Not(Next(b)))),
    And((a, TRUE)),
]


@pytest.mark.parametrize("formula", WRITTEN, ids=str)
def test_what_the_writer_prints_parses_back_to_the_same_formula(formula: Formula) -> None:
    assert parse_infix(to_infix(formula)) == formula


def _random_formula(rng: random.Random, depth: int) -> Formula:
    names = ("a", "b", "c", "d")
    if depth == 0 or rng.random() < 0.2:
        leaf = rng.randrange(4)
        if leaf == 0:
            return rng.choice((TRUE, FALSE))
        name = Var(rng.choice(names))
        return Next(name) if leaf == 1 else name
    kind = rng.randrange(5)
    if kind == 0:
        return Not(_random_formula(rng, depth - 1))
    if kind in (1, 2):
        args = tuple(_random_formula(rng, depth - 1) for _ in range(rng.randint(2, 3)))
        return And(args) if kind == 1 else Or(args)
    lhs, rhs = _random_formula(rng, depth - 1), _random_formula(rng, depth - 1)
    return Implies(lhs, rhs) if kind == 3 else Iff(lhs, rhs)


def test_random_formulas_round_trip() -> None:
    rng = random.Random(11)
    for _ in range(300):
        formula = _random_formula(rng, 5)
        assert parse_infix(to_infix(formula)) == formula, to_infix(formula)


def test_next_of_a_compound_is_written_on_its_variables() -> None:
    assert to_infix(Next(And((a, Not(b))))) == "a' & !b'"
    assert parse_infix(to_infix(Next(And((a, Not(b)))))) == And((Next(a), Not(Next(b))))


# --------------------------------------------------------------------------- deep input


def _negations(f: Formula) -> int:
    depth = 0
    while isinstance(f, Not):
        f, depth = f.arg, depth + 1
    return depth


@pytest.mark.parametrize("text", ["!" * 5000 + "a", "!(" * 5000 + "a" + ")" * 5000])
def test_deeply_nested_formulas_are_refused_without_recursion(text: str) -> None:
    depth = text.count("!")
    with pytest.raises(InputError, match=f"nested {depth} levels deep: at most 100 levels"):
        parse_infix(text, {"a"})
    with pytest.raises(InputError, match=f"nested {depth} levels deep") as info:
        parse_ltl(f"[]<>({text})", file="deep.ltl", line=3)
    assert info.value.location == Location("deep.ltl", 3, 1)


@pytest.mark.parametrize(
    "text", ["!(" * MAX_NESTING + "a" + ")" * MAX_NESTING, "(" * 5000 + "!a" + ")" * 5000]
)
def test_formulas_nested_to_the_limit_parse_without_recursion(text: str) -> None:
    depth = text.count("!")  # parentheses alone nest no operator
    assert _negations(parse_infix(text, {"a"})) == depth
    [(kind, formula)] = parse_ltl(f"[]<>({text})")
    assert kind == "liveness" and _negations(formula) == depth
