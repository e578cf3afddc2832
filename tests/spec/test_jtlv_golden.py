"""The demo specification of ``reference/ltlmop.md`` §2.4 gives the formulas of LTLMoP's real
``.ltl`` output (regions r1-r2-r3-r4 in a line, sensor person, action radio)."""

from __future__ import annotations

from fprimepy.formats.infix import parse_ltl
from fprimepy.formats.jtlv import game_to_ltl
from fprimepy.logic.formula import TRUE, Formula
from fprimepy.logic.game import Part
from fprimepy.spec import Regions, make_encoding
from tests.spec.speckit import compile_text, equivalent, normalise

DEMO = """\
Env starts with false
Robot starts in r1 with false
Infinitely often not person
Do radio if and only if you are sensing person
If you are sensing person then stay there
Visit r1
Visit r4
"""

# LTLMoP's output, copied from the reference (createJTLVinput.createLTLfile on the demo spec)
ASSUMPTIONS = """
     !e.person &
    [](TRUE) &
     []<>(  !  e.person)
"""
GUARANTEES = """
     ((!s.bit0 & !s.bit1)) &
     !s.radio &
     []((( next(e.person) ) ) <-> (  next(s.radio)) ) &
     []((( next(e.person) ) ) -> ( (next(s.bit0) <-> s.bit0) & (next(s.bit1) <-> s.bit1) )) &
     []<>( (!s.bit0 & !s.bit1)) &
     []<>( (s.bit0 & s.bit1))
&
    ( (!s.bit0 & !s.bit1)
         | (!s.bit0 & s.bit1)
         | (s.bit0 & !s.bit1)
         | (s.bit0 & s.bit1)
    )
&
     []( ((!s.bit0 & !s.bit1)) -> ( ((!next(s.bit0) & !next(s.bit1)))
                            | ((!next(s.bit0) & next(s.bit1)))  ) )  &
     []( ((!s.bit0 & s.bit1)) -> ( ((!next(s.bit0) & next(s.bit1)))
                            | ((!next(s.bit0) & !next(s.bit1)))
                            | ((next(s.bit0) & !next(s.bit1)))  ) )  &
     []( ((s.bit0 & !s.bit1)) -> ( ((next(s.bit0) & !next(s.bit1)))
                            | ((!next(s.bit0) & next(s.bit1)))
                            | ((next(s.bit0) & next(s.bit1)))  ) )  &
     []( ((s.bit0 & s.bit1)) -> ( ((next(s.bit0) & next(s.bit1)))
                            | ((next(s.bit0) & !next(s.bit1)))  ) )  &
[]          ( (!s.bit0 & !s.bit1)
                 | (!s.bit0 & s.bit1)
                 | (s.bit0 & !s.bit1)
                 | (s.bit0 & s.bit1)
            )
"""


def _line4() -> Regions:
    names = ("r1", "r2", "r3", "r4")
    adjacency = {
        r: frozenset(names[j] for j in (i - 1, i + 1) if 0 <= j < 4) for i, r in enumerate(names)
    }
    return Regions(make_encoding(names, "binary"), {r: (r,) for r in names}, adjacency)


def _meaningful(parts: set[tuple[Part, Formula]]) -> set[tuple[Part, Formula]]:
    """Without conjuncts that are true anyway (LTLMoP's fillers and its valid-code check,
    which is trivially true when every code names a region)."""
    return {(p, f) for p, f in parts if not equivalent(f, TRUE)}


def _reference(side: str, text: str) -> set[tuple[Part, Formula]]:
    items: list[tuple[Part, Formula]] = [
        (f"{side}_{kind}", f)  # type: ignore[misc]
        for kind, f in parse_ltl(" ".join(text.split()))
    ]
    return _meaningful(normalise(items))


def test_demo_spec_gives_ltlmop_ltl() -> None:
    game = compile_text(
        DEMO, sensors=("person",), actions=("radio",), customs=(), regions=_line4()
    ).game
    ours = _meaningful(normalise((p, c.formula) for p, c in game.conjuncts()))
    want = _reference("env", ASSUMPTIONS) | _reference("sys", GUARANTEES)
    assert ours == want


def test_demo_ltl_file_parses_to_the_same_conjuncts() -> None:
    game = compile_text(
        DEMO, sensors=("person",), actions=("radio",), customs=(), regions=_line4()
    ).game
    text = game_to_ltl(game)
    assumptions, guarantees = text.split("LTLSPEC -- Guarantees")
    body_a = assumptions.split("LTLSPEC -- Assumptions")[1].strip().rstrip(";")
    body_g = guarantees.strip().rstrip(";")
    assert _reference("env", body_a) | _reference("sys", body_g) == _reference(
        "env", ASSUMPTIONS
    ) | _reference("sys", GUARANTEES)
