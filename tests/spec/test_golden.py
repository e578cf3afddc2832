"""Every sentence form of LTLMoP's structured parser gives the LTL in ``reference/ltlmop.md`` §1.4.

The reference formulas are LTLMoP's real output (region codes written out: r1 = 000 ... r5 = 100,
bit0 the most significant bit); they are parsed with fprimepy's infix reader and compared with the
compiled game as sets of conjuncts, ``next`` pushed to the variables.
"""

from __future__ import annotations

import pytest

from tests.spec.speckit import compile_text, reference, sentence_conjuncts

R = {
    "r1": "(!s.bit0 & !s.bit1 & !s.bit2)",
    "r2": "(!s.bit0 & !s.bit1 & s.bit2)",
    "r3": "(!s.bit0 & s.bit1 & !s.bit2)",
    "r4": "(!s.bit0 & s.bit1 & s.bit2)",
    "r5": "(s.bit0 & !s.bit1 & !s.bit2)",
}
N = {
    k: v.replace("s.bit", "next(s.bit")
    .replace("bit0", "bit0)")
    .replace("bit1", "bit1)")
    .replace("bit2", "bit2)")
    for k, v in R.items()
}
STAY = "( (next(s.bit0) <-> s.bit0) & (next(s.bit1) <-> s.bit1) & (next(s.bit2) <-> s.bit2) )"


def _fill(ltl: str) -> str:
    for name in ("r1", "r2", "r3", "r4", "r5"):
        ltl = ltl.replace(f"NEXT_{name}", N[name]).replace(f"CODE_{name}", R[name])
    return ltl.replace("STAY", STAY)


CASES: list[tuple[str, list[tuple[str, str]]]] = [
    # initial conditions
    ("Env starts with false", [("env_init", "!e.person & !e.fire")]),
    ("Environment starts with person and not fire", [("env_init", "( e.person & ! e.fire)")]),
    ("Robot starts in r1", [("sys_init", "( (!s.bit0 & !s.bit1 & !s.bit2))")]),
    (
        "Robot starts in r1 with false",
        [("sys_init", "((!s.bit0 & !s.bit1 & !s.bit2)) & !s.pick_up & !s.radio & !s.carrying")],
    ),
    ("You start with radio and not pick_up", [("sys_init", "( s.radio & ! s.pick_up)")]),
    ("Robot starts with true", [("sys_init", "s.pick_up & s.radio & s.carrying")]),
    # safety
    ("Do radio", [("sys_safety", "[]( next(s.radio))")]),
    ("Do not r3", [("sys_safety", "[]( ! (!next(s.bit0) & next(s.bit1) & !next(s.bit2)))")]),
    ("Always not r3", [("sys_safety", "[]( ! (!next(s.bit0) & next(s.bit1) & !next(s.bit2)))")]),
    (
        "Always r1 or r2",
        [
            (
                "sys_safety",
                "[]( (!next(s.bit0) & !next(s.bit1) & !next(s.bit2)) | "
                "(!next(s.bit0) & !next(s.bit1) & next(s.bit2)))",
            )
        ],
    ),
    ("Always not (person and fire)", [("env_safety", "[]( ! (next(e.person) & next(e.fire)))")]),
    # liveness
    ("Visit r1", [("sys_liveness", "[]<>( (!s.bit0 & !s.bit1 & !s.bit2))")]),
    ("Go to r2", [("sys_liveness", "[]<>( (!s.bit0 & !s.bit1 & s.bit2))")]),
    (
        "Visit r1 or r2",
        [("sys_liveness", "[]<>( (!s.bit0 & !s.bit1 & !s.bit2) | (!s.bit0 & !s.bit1 & s.bit2))")],
    ),
    ("Infinitely often do radio", [("sys_liveness", "[]<>( s.radio)")]),
    ("Infinitely often person", [("env_liveness", "[]<>( e.person)")]),
    # go to and stay
    (
        "Go to r5 and stay there",
        [
            ("sys_safety", "[](( (s.bit0 & !s.bit1 & !s.bit2)) -> STAY)"),
            ("sys_liveness", "[]<>( (s.bit0 & !s.bit1 & !s.bit2))"),
        ],
    ),
    # conditionals
    (
        "If you are sensing person then do radio",
        [("sys_safety", "[]((( next(e.person) ) ) -> ( next(s.radio)) )")],
    ),
    (
        "If you sensed person then do radio",
        [("sys_safety", "[]((( e.person ) ) -> ( next(s.radio)) )")],
    ),
    (
        "If you activated radio then do radio",
        [("sys_safety", "[]((( s.radio ) ) -> ( next(s.radio)) )")],
    ),
    (
        "If you are sensing person then do radio and pick_up",
        [("sys_safety", "[]((( next(e.person) ) ) -> ( next(s.radio) & next(s.pick_up)) )")],
    ),
    (
        "If you are in r1 and you are sensing fire then do not radio",
        [
            (
                "sys_safety",
                "[]((( (!next(s.bit0) & !next(s.bit1) & !next(s.bit2)) ) & ( next(e.fire) ) ) -> "
                "( ! next(s.radio)) )",
            )
        ],
    ),
    (
        "If you were in r1 then do not person",
        [("env_safety", "[]((( (!s.bit0 & !s.bit1 & !s.bit2) ) ) -> ( ! next(e.person)) )")],
    ),
    (
        "If you are in r1 then do not person",
        [("env_safety", "[]((( (!s.bit0 & !s.bit1 & !s.bit2) ) ) -> ( ! next(e.person)) )")],
    ),
    (
        "If you are sensing fire then always not r4",
        [
            (
                "sys_safety",
                "[]((( next(e.fire) ) ) -> ( ! (!next(s.bit0) & next(s.bit1) & next(s.bit2))) )",
            )
        ],
    ),
    (
        "If you are sensing person then visit r2",
        [("sys_liveness", "[]<>((( e.person ) ) -> ( (!s.bit0 & !s.bit1 & s.bit2)) )")],
    ),
    (
        "If you are sensing person then infinitely often not fire",
        [("env_liveness", "[]<>((( e.person ) ) -> ( ! e.fire) )")],
    ),
    (
        "Do pick_up if and only if you are sensing person and you are not activating carrying",
        [
            (
                "sys_safety",
                "[]((( next(e.person) ) & !( next(s.carrying) ) ) <-> ( next(s.pick_up)) )",
            )
        ],
    ),
    (
        "Do radio unless you are sensing fire",
        [("sys_safety", "[](( next(s.radio)) | (( next(e.fire) ) ))")],
    ),
    (
        "Do not carrying unless you are in r2",
        [
            (
                "sys_safety",
                "[](( ! next(s.carrying)) | (( (!next(s.bit0) & !next(s.bit1) & next(s.bit2)) ) ))",
            )
        ],
    ),
    (
        "If you are activating radio or you were activating radio then stay there",
        [("sys_safety", "[]((( next(s.radio) ) | ( s.radio ) ) -> STAY)")],
    ),
    (
        "If you are sensing person then stay there",
        [("sys_safety", "[]((( next(e.person) ) ) -> STAY)")],
    ),
    (
        "If you are not sensing fire then go to r5 and stay there",
        [
            ("sys_safety", "[]((!( e.fire ) ) -> (( (s.bit0 & !s.bit1 & !s.bit2)) -> STAY) )"),
            ("sys_liveness", "[]<>((!( e.fire ) ) -> ( (s.bit0 & !s.bit1 & !s.bit2)) )"),
        ],
    ),
    # edges
    (
        "If start of person then do radio",
        [("sys_safety", "[]((( !(e.person) & next(e.person) ) ) -> ( next(s.radio)) )")],
    ),
    (
        "Do radio if and only if end of fire",
        [("sys_safety", "[]((( (e.fire) & !next(e.fire) ) ) <-> ( next(s.radio)) )")],
    ),
    # memory
    (
        "carrying is set on pick_up and reset on radio",
        [
            (
                "sys_safety",
                "([](( (s.pick_up) & !(s.radio)) -> next(s.carrying)) ) & "
                "([]( (s.radio) -> !next(s.carrying)) ) & "
                "([](( (s.carrying) & !(s.radio)) -> next(s.carrying)) ) & "
                "([](( !(s.carrying) & !(s.pick_up)) -> !next(s.carrying)) )",
            )
        ],
    ),
    (
        "carrying is set on person and reset on fire",
        [
            (
                "sys_safety",
                "([](( (next(e.person)) & !(next(e.fire))) -> next(s.carrying)) ) & "
                "([]( (next(e.fire)) -> !next(s.carrying)) ) & "
                "([](( (s.carrying) & !(next(e.fire))) -> next(s.carrying)) ) & "
                "([](( !(s.carrying) & !(next(e.person))) -> !next(s.carrying)) )",
            )
        ],
    ),
    (
        "carrying is set on r2 and pick_up and reset on false",
        [
            (
                "sys_safety",
                "([](( (CODE_r2 & s.pick_up) & !(FALSE)) -> next(s.carrying)) ) & "
                "([]( (FALSE) -> !next(s.carrying)) ) & "
                "([](( (s.carrying) & !(FALSE)) -> next(s.carrying)) ) & "
                "([](( !(s.carrying) & !(CODE_r2 & s.pick_up)) -> !next(s.carrying)) )",
            )
        ],
    ),
    # toggle
    (
        "carrying is toggled on person",
        [
            (
                "sys_safety",
                "([](( (s.carrying) & (((e.person ) ))) -> !next(s.carrying)) ) & "
                "([](( !(s.carrying) & (((e.person ) ))) -> next(s.carrying)) ) & "
                "([](( (s.carrying) & !(((e.person ) ))) -> next(s.carrying)) ) & "
                "([](( !(s.carrying) & !(((e.person ) ))) -> !next(s.carrying)) )",
            )
        ],
    ),
    # groups and quantifiers
    (
        "Group rooms is r1, r2, r3\nVisit all rooms",
        [("sys_liveness", "[]<>(CODE_r1) & []<>(CODE_r2) & []<>(CODE_r3)")],
    ),
    (
        "Group rooms is r1, r2, r3\nIf you are not activating carrying then visit all rooms",
        [
            (
                "sys_liveness",
                "[]<>((!( s.carrying ) ) -> (CODE_r1)) & []<>((!( s.carrying ) ) -> (CODE_r2)) & "
                "[]<>((!( s.carrying ) ) -> (CODE_r3))",
            )
        ],
    ),
    (
        "Group rooms is r1, r2, r3\nGo to any rooms",
        [("sys_liveness", "[]<>( (CODE_r1 | CODE_r2 | CODE_r3) )")],
    ),
    (
        "Group rooms is r1, r2, r3\nRobot starts in any room with false",
        [("sys_init", "((CODE_r1 | CODE_r2 | CODE_r3)) & !s.pick_up & !s.radio & !s.carrying")],
    ),
    (
        "Group rooms is r1, r2, r3\nIf you are in any room then do radio",
        [("sys_safety", "[](( (NEXT_r1 | NEXT_r2 | NEXT_r3) ) -> ( next(s.radio)) )")],
    ),
    (
        "Group rooms is r1, r2, r3\nAlways not all rooms",
        [("sys_safety", "[]( ! NEXT_r1 ) & []( ! NEXT_r2 ) & []( ! NEXT_r3 )")],
    ),
    (
        "Group rooms is r1, r2, r3\ncarrying is set on any rooms and reset on radio",
        [
            (
                "sys_safety",
                "([](( (CODE_r1 | CODE_r2 | CODE_r3) & !(s.radio)) -> next(s.carrying)) ) & "
                "([]( (s.radio) -> !next(s.carrying)) ) & "
                "([](( (s.carrying) & !(s.radio)) -> next(s.carrying)) ) & "
                "([](( !(s.carrying) & !(CODE_r1 | CODE_r2 | CODE_r3)) -> !next(s.carrying)) )",
            )
        ],
    ),
    # after each time
    (
        "After each time you are sensing person, visit r2",
        [
            (
                "sys_safety",
                "([]( next(s.m__person_without_r2) <-> ( (( ( next( e.person ) ) ) | "
                "s.m__person_without_r2 ) & !(( NEXT_r2 )))) ) & "
                "([]( (!s.m__person_without_r2 & next(s.m__person_without_r2)) -> (STAY) ) )",
            ),
            ("sys_liveness", "([]<>((s.m__person_without_r2) -> (( CODE_r2 )) ) )"),
            # fprimepy's fix: the memory starts false
            ("sys_init", "!s.m__person_without_r2"),
        ],
    ),
]


@pytest.mark.parametrize(("text", "expected"), CASES, ids=[c[0].splitlines()[-1] for c in CASES])
def test_sentence_gives_reference_ltl(text: str, expected: list[tuple[str, str]]) -> None:
    want = set()
    for part, ltl in expected:
        want |= reference(part, _fill(ltl))  # type: ignore[arg-type]
    assert sentence_conjuncts(compile_text(text)) == want
