"""The fixes of LTLMoP's bugs (``reference/ltlmop.md`` §7) and fprimepy's additions to the language."""

from __future__ import annotations

from fprimepy.logic.formula import And, Iff, Next, Or, Var
from fprimepy.spec import ast, parse_sentence
from tests.spec.speckit import LINE, compile_text, line_regions, reference, sentence_conjuncts

STAY = "(next(s.bit0) <-> s.bit0) & (next(s.bit1) <-> s.bit1) & (next(s.bit2) <-> s.bit2)"


def test_always_do_and_always_sense_are_safety_sentences() -> None:
    assert sentence_conjuncts(compile_text("Always do radio")) == reference(
        "sys_safety", "[](next(s.radio))"
    )
    assert sentence_conjuncts(compile_text("always sense person")) == reference(
        "env_safety", "[](next(e.person))"
    )


def test_trailing_period_semicolon_and_inline_comment_are_accepted() -> None:
    expected = reference("sys_liveness", "[]<>(!s.bit0 & s.bit1 & !s.bit2)")
    assert sentence_conjuncts(compile_text("visit r3.")) == expected
    assert sentence_conjuncts(compile_text("Visit r3;")) == expected
    assert sentence_conjuncts(compile_text("visit r3   # the kitchen")) == expected


def test_keywords_are_case_insensitive() -> None:
    assert sentence_conjuncts(compile_text("VISIT r1 OR r2")) == sentence_conjuncts(
        compile_text("visit r1 or r2")
    )


def test_bare_stay_there_keeps_every_region_bit() -> None:
    assert sentence_conjuncts(compile_text("Stay there")) == reference("sys_safety", f"[]({STAY})")


def test_visit_at_least_once_uses_a_memory_that_starts_with_the_region() -> None:
    compiled = compile_text("If you are sensing person then visit r2 at least once")
    m = "m_once_r2"
    assert compiled.internal == (m,)
    assert m in compiled.game.sys_vars
    r2 = "(!s.bit0 & !s.bit1 & s.bit2)"
    n2 = "(!next(s.bit0) & !next(s.bit1) & next(s.bit2))"
    want = (
        reference("sys_init", f"s.{m} <-> {r2}")
        | reference("sys_safety", f"[](next(s.{m}) <-> (s.{m} | {n2}))")
        | reference("sys_liveness", f"[]<>(e.person -> s.{m})")
    )
    assert sentence_conjuncts(compiled) == want


def test_repeatedly_is_a_liveness() -> None:
    assert sentence_conjuncts(compile_text("Repeatedly visit r4")) == reference(
        "sys_liveness", "[]<>(!s.bit0 & s.bit1 & s.bit2)"
    )


def test_symbolic_operators_are_accepted_as_in_the_thesis() -> None:
    # thesis §4.1.2: "you start in left and !nofly with false"
    assert sentence_conjuncts(
        compile_text("you start in r1 & !r2 with false")
    ) == sentence_conjuncts(compile_text("you start in r1 and not r2 with false"))


def test_each_copies_the_sentence_per_member_of_a_sensor_group() -> None:
    text = (
        "Group alarms is person, fire\n"
        "Group answers is pick_up, radio\n"
        "If you are sensing each alarms then do the corresponding answers\n"
    )
    assert sentence_conjuncts(compile_text(text)) == reference(
        "sys_safety", "[](next(e.person) -> next(s.pick_up)) & [](next(e.fire) -> next(s.radio))"
    )


def test_corresponding_follows_a_correspondence_line_over_position() -> None:
    text = (
        "Group alarms is person, fire\n"
        "Group answers is pick_up, radio\n"
        "person, fire correspond to radio, pick_up\n"
        "Do the corresponding answers if and only if you are sensing any alarms\n"
    )
    assert sentence_conjuncts(compile_text(text)) == reference(
        "sys_safety",
        "[](next(e.person) <-> next(s.radio)) & [](next(e.fire) <-> next(s.pick_up))",
    )


def test_each_memory_target_with_corresponding_region() -> None:
    text = (
        "Group tasks is pick_up, radio\n"
        "Group places is r1, r2\n"
        "Each tasks is set on carrying and the corresponding places and reset on person\n"
    )
    r1, r2 = "(!s.bit0 & !s.bit1 & !s.bit2)", "(!s.bit0 & !s.bit1 & s.bit2)"

    def memory(p: str, st: str) -> str:
        return (
            f"[]((({st}) & !next(e.person)) -> next(s.{p})) & [](next(e.person) -> !next(s.{p})) & "
            f"[]((s.{p} & !next(e.person)) -> next(s.{p})) & "
            f"[]((!s.{p} & !({st})) -> !next(s.{p}))"
        )

    assert sentence_conjuncts(compile_text(text)) == reference(
        "sys_safety", memory("pick_up", f"s.carrying & {r1}")
    ) | reference("sys_safety", memory("radio", f"s.carrying & {r2}"))


def test_group_members_empty_is_ignored_and_are_works_like_is() -> None:
    assert sentence_conjuncts(
        compile_text("Group spots are r1, empty, r2\nVisit all spots")
    ) == sentence_conjuncts(compile_text("Visit r1\nVisit r2"))


def test_toggled_when_is_toggled_on() -> None:
    assert sentence_conjuncts(compile_text("carrying is toggled when person")) == (
        sentence_conjuncts(compile_text("carrying is toggled on person"))
    )


def test_comma_before_then_is_accepted() -> None:
    assert sentence_conjuncts(compile_text("If you are sensing fire, then do radio")) == (
        sentence_conjuncts(compile_text("If you are sensing fire then do radio"))
    )


def test_plural_group_name_also_defines_the_singular() -> None:
    compiled = compile_text("Group rooms is r1, r2\nIf you are in any room then do radio")
    assert len(sentence_conjuncts(compiled)) == 1


def test_topology_allows_staying_and_moving_to_neighbours_only() -> None:
    compiled = compile_text("Visit r1")
    topology = [c for c in compiled.game.sys_safety if c.origin.kind == "topology"]
    assert [c.origin.text for c in topology] == [
        "from r1 go to r1 or r2",
        "from r2 go to r2 or r1, r3",
        "from r3 go to r3 or r2, r4",
        "from r4 go to r4 or r3, r5",
        "from r5 go to r5 or r4",
    ]
    code = reference(
        "sys_safety",
        "[]((s.bit0 & !s.bit1 & !s.bit2) -> ((next(s.bit0) & !next(s.bit1) & !next(s.bit2)) | "
        "(!next(s.bit0) & next(s.bit1) & next(s.bit2))))",
    )
    assert code == {("sys_safety", topology[-1].formula)}


def test_binary_encoding_has_msb_first_bits_and_valid_code_constraints() -> None:
    game = compile_text("Visit r5").game
    enc = game.region_encoding
    assert enc is not None
    assert enc.bits == ("bit0", "bit1", "bit2")
    assert enc.valuation_of("r5") == {"bit0": True, "bit1": False, "bit2": False}
    assert game.sys_vars[-3:] == ("bit0", "bit1", "bit2")
    region = [c for _, c in game.conjuncts() if c.origin.kind == "region"]
    assert [c.origin.text for c in region] == [
        "start in a valid region code",
        "always in a valid region code",
    ]


def test_onehot_encoding_has_one_variable_per_piece_and_exactly_one_true() -> None:
    compiled = compile_text("Visit r2\nStay there", regions=line_regions("onehot"))
    game = compiled.game
    assert game.region_encoding is not None and game.region_encoding.scheme == "onehot"
    assert game.sys_vars[-5:] == ("r1", "r2", "r3", "r4", "r5")
    assert ("sys_liveness", Var("r2")) in sentence_conjuncts(compiled)
    stay = [c.formula for c in game.sys_safety if c.origin.line == 2]
    assert stay == [And(tuple(Iff(Next(Var(r)), Var(r)) for r in LINE))]
    init = [c.formula for c in game.sys_init if c.origin.kind == "region"]
    assert isinstance(init[0], Or) and len(init[0].args) == 5


def test_sentences_keep_their_line_and_column() -> None:
    sentence = parse_sentence("  If you are sensing person then visit r2", line=12, file="x.txt")
    assert isinstance(sentence, ast.Conditional)
    assert sentence.pos == ast.Pos(12, 3)
    assert isinstance(sentence.condition, ast.Tensed)
    assert sentence.condition.pos == ast.Pos(12, 6)
    assert sentence.condition.body == ast.Name("person", ast.Pos(12, 22))


def test_every_conjunct_names_its_sentence() -> None:
    compiled = compile_text("Env starts with false\n\n# patrol\nVisit r1\n", file="m.txt")
    origins = {
        (c.origin.line, c.origin.text)
        for _, c in compiled.game.conjuncts()
        if c.origin.kind == "sentence"
    }
    assert origins == {(1, "Env starts with false"), (4, "Visit r1")}
    assert [(s.line, s.kind) for s in compiled.sentences] == [(1, "EnvInit"), (4, "Plain")]


def test_present_tense_robot_condition_in_an_assumption_warns() -> None:
    compiled = compile_text("If you are in r1 then do not person", file="w.txt")
    assert compiled.warnings[0] == (
        "w.txt:1:15: warning: r1 is a robot proposition and should be in the past tense in an "
        "environment safety requirement; it is read in the current state"
    )


def test_unused_propositions_are_reported() -> None:
    compiled = compile_text("Do radio", file="u.txt")
    assert compiled.warnings == (
        "u.txt: warning: these propositions seem to be unused: person, fire, pick_up, carrying",
    )


def test_liveness_mixing_sensors_and_robot_follows_the_first_and_warns() -> None:
    compiled = compile_text("Infinitely often person or radio", file="m.txt")
    assert [p for p, _ in sentence_conjuncts(compiled)] == ["env_liveness"]
    assert compiled.warnings[0] == (
        "m.txt:1:18: warning: this goal mixes sensor and robot propositions; it is an environment "
        "goal because 'person' comes first (as in LTLMoP)"
    )
