"""Diagnosis of LTLMoP's own failing examples: every commented case of ``unsynth_simple.spec``,
uncommented one at a time, and ``unsynth_counter.spec``; compiled by ``fprimepy.spec``."""

from __future__ import annotations

import io
from collections.abc import Iterator
from pathlib import Path

import pytest
from rich.console import Console

from fprimepy.logic import GR1Game
from fprimepy.spec import compile_path
from fprimepy.synth.diagnosis import diagnose, explain
from tests.shared import need, shared_path

UNSYNTH = shared_path("corpus/ltlmop/unsynth")
SIMPLE = UNSYNTH / "unsynth_simple.spec"
SPEC_HEADER = "Spec: # Specification in structured English\n"

pytestmark = pytest.mark.usefixtures("corpus")


def cases() -> list[tuple[str, list[str]]]:
    """The ``##Title`` blocks of the Spec section, each with its sentences uncommented."""
    body = SIMPLE.read_text().partition(SPEC_HEADER)[2]
    found: list[tuple[str, list[str]]] = []
    title = ""
    lines: list[str] = []
    for raw in body.splitlines():
        if raw.startswith("##"):
            if title and lines:
                found.append((title, lines))
            title, lines = raw.strip("#").strip(), []
            continue
        sentence = (raw[1:] if raw.startswith("#") else raw).strip()
        if sentence:
            lines.append(sentence)
    if title and lines:
        found.append((title, lines))
    return found


def write_case(directory: Path, name: str, sentences: list[str]) -> Path:
    """The corpus file with only ``sentences`` in its Spec section. The cases use the sensor
    ``person``, which the file leaves disabled, so it is enabled; the map path is made absolute."""
    head = SIMPLE.read_text().partition(SPEC_HEADER)[0]
    head = head.replace("person, 0", "person, 1")
    head = head.replace(
        "../firefighting/floorplan.regions",
        str(UNSYNTH.parent / "firefighting" / "floorplan.regions"),
    )
    path = directory / f"{name}.spec"
    path.write_text(head + SPEC_HEADER + "\n".join(sentences) + "\n")
    return path


# title -> (agent, kind, LTLMoP's message, the core's sentences)
EXPECTED: dict[str, tuple[str, str, str, tuple[str, ...]]] = {
    "System safety unsatisfiable -- single step": (
        "system",
        "unsatisfiable",
        "System initial condition inconsistent with transition relation.",
        ("Robot starts in deck", "Always porch"),
    ),
    "Environment safety unsatisfiable -- single step": (
        "environment",
        "unsatisfiable",
        "Environment transition relation is unsatisfiable.",
        ("Always person and not person",),
    ),
    "Multi-step unsatisfiability": (
        "system",
        "unsatisfiable",
        "System transition relation is unsatisfiable.",
        (
            "If you activated drop then do not drop",
            "If you activated drop then do drop",
            "If you did not activate drop then do drop",
        ),
    ),
    "System liveness and safety unsatisfiable": (
        "system",
        "unsatisfiable",
        "System highlighted goal(s) inconsistent with transition relation: 0",
        ("Always not porch", "Infinitely often porch"),
    ),
    "Environment liveness and safety unsatisfiable": (
        "environment",
        "unsatisfiable",
        "Environment highlighted goal(s) inconsistent with transition relation: 0",
        ("Always not person", "Infinitely often person"),
    ),
    "System safety unrealizable -- single step": (
        "system",
        "unrealizable",
        "System is unrealizable because the environment can force a safety violation.",
        # deck is not next to the porch: the sentence alone, with the map, is unrealizable
        ("If you are sensing person then do porch",),
    ),
    "Environment safety unrealizable -- single step": (
        "environment",
        "unrealizable",
        "Environment is unrealizable because the system can force a safety violation.",
        ("Always not person", "If you were in porch then do  person"),
    ),
    "Multi-step unrealizability": (
        "system",
        "unrealizable",
        "System is unrealizable because the environment can force a safety violation.",
        (
            "If you are activating drop or you activated drop then stay there",
            "If you did not activate pick_up then always not porch",
        ),
    ),
    "System liveness unrealizable": (
        "system",
        "unrealizable",
        "System highlighted goal(s) unrealizable: 0",
        ("Visit porch", "If you are sensing fire then do not porch"),
    ),
    "Environment liveness unrealizable": (
        "environment",
        "unrealizable",
        "Environment highlighted goal(s) unrealizable: 0",
        ("Visit not person", "If you were in deck then do person"),
    ),
}


def test_every_case_of_the_corpus_file_is_covered() -> None:
    assert [title for title, _ in cases()] == list(EXPECTED)


@pytest.fixture(scope="module")
def games(tmp_path_factory: pytest.TempPathFactory) -> dict[str, GR1Game]:
    need("corpus/ltlmop/unsynth")  # module scope: before the function-scoped `corpus` fixture
    directory = tmp_path_factory.mktemp("unsynth")
    return {
        title: compile_path(str(write_case(directory, f"case{k}", sentences))).game
        for k, (title, sentences) in enumerate(cases())
    }


@pytest.mark.parametrize("title", list(EXPECTED))
def test_ltlmop_unsynth_case_is_diagnosed_in_ltlmops_words(
    title: str, games: dict[str, GR1Game]
) -> None:
    agent, kind, message, core = EXPECTED[title]
    d = diagnose(games[title], semantics="robotics")
    assert (d.agent, d.kind, d.message) == (agent, kind, message)
    assert tuple(c.origin.text for c in d.core) == core
    assert all(c.origin.kind == "sentence" and c.origin.line for c in d.core)


def test_unsynth_counter_is_goal_0_unrealizable_as_jtlv_says() -> None:
    # the corpus README: JTLV debug prints "System highlighted goal(s) unrealizable: 0"
    game = compile_path(str(UNSYNTH / "unsynth_counter.spec")).game
    d = diagnose(game, semantics="robotics")
    assert d.message == "System highlighted goal(s) unrealizable: 0"
    assert [c.origin.text for c in d.core] == [
        "Visit porch",
        "if you are sensing fire then do not living",
        "if you are sensing person then do not kitchen",
    ]
    assert [c.origin.line for c in d.core] == [49, 51, 52]


def test_replay_of_the_fire_case_blocks_the_porch(games: dict[str, GR1Game]) -> None:
    game = games["System liveness unrealizable"]
    feed: Iterator[str] = iter(["region=p1", "region=p2", "quit"])
    console = Console(file=io.StringIO(), width=300, color_system=None)
    assert explain(game, semantics="robotics", console=console, read=lambda _: next(feed)) == 3
    out = console.file.getvalue()  # type: ignore[attr-defined]
    assert "Your goal: " in out
    assert '"Visit porch"' in out
    assert "Replay ended." in out


def test_replay_of_a_deadlock_case_ends_in_checkmate(games: dict[str, GR1Game]) -> None:
    game = games["System safety unrealizable -- single step"]
    console = Console(file=io.StringIO(), width=300, color_system=None)
    assert explain(game, semantics="robotics", console=console, read=lambda _: "quit") == 3
    out = console.file.getvalue()  # type: ignore[attr-defined]
    assert out.rstrip().endswith(
        "Environment: fire=0 person=1 hazardous_item=0\nCheckmate: no possible system moves."
    )


def test_counterstrategy_of_unsynth_counter_wins_every_play() -> None:
    import itertools

    import networkx as nx

    from fprimepy.logic.formula import evaluate
    from fprimepy.synth.diagnosis import counterstrategy

    game = compile_path(str(UNSYNTH / "unsynth_counter.spec")).game
    aut = counterstrategy(game, semantics="robotics")
    assert aut.initial
    values = {s: {**st.inputs, **st.outputs} for s, st in aut.states.items()}

    def holds(part: str, cur: dict[str, bool], nxt: dict[str, bool]) -> bool:
        return all(evaluate(c.formula, cur, nxt) for c in game.part(part))  # type: ignore[arg-type]

    graph = nx.DiGraph()
    for s, st in aut.states.items():
        cur = values[s]
        moves = {tuple(values[t][v] for v in game.env_vars) for t in st.successors}
        assert len(moves) <= 1  # the environment plays one move
        for t in st.successors:
            assert holds("env_safety", cur, values[t])
            assert holds("sys_safety", cur, values[t])
            graph.add_edge(s, t)
        if st.successors:
            # every answer the system's safety allows is a successor
            env_next = {v: values[st.successors[0]][v] for v in game.env_vars}
            legal = 0
            for bits in itertools.product((False, True), repeat=len(game.sys_vars)):
                nxt = env_next | dict(zip(game.sys_vars, bits, strict=True))
                legal += holds("sys_safety", cur, nxt)
            assert legal == len(st.successors)
    # the only goal ("Visit porch") is never on a cycle: every play visits it finitely often
    goal = game.sys_liveness[0].formula
    component = {s: k for k, c in enumerate(nx.strongly_connected_components(graph)) for s in c}
    for s, t in graph.edges:
        if evaluate(goal, values[t]):
            assert component[s] != component[t]


def test_replay_accepts_the_maps_region_names() -> None:
    compiled = compile_path(str(UNSYNTH / "unsynth_counter.spec"))
    assert compiled.decomposition is not None
    mapping = compiled.decomposition.mapping
    feed: Iterator[str] = iter(["region=kitchn", "region=porch", "quit"])
    console = Console(file=io.StringIO(), width=300, color_system=None)
    code = explain(
        compiled.game,
        semantics="robotics",
        console=console,
        read=lambda _: next(feed),
        region_names=mapping,
    )
    assert code == 3
    out = console.file.getvalue()  # type: ignore[attr-defined]
    # the robot's place by the region's name (the porch, deck, ... are one piece each)
    assert "robot region=deck radio=0" in out
    assert "Invalid input: unknown region 'kitchn' (did you mean 'kitchen'?)" in out
    # the porch is not next to the deck
    assert (
        "Invalid move because it violates: [topology] from deck go to deck or kitchen, bedroom"
        in out
    )


def test_synth_explain_names_the_regions_the_user_wrote(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from fprimepy.cli import main

    monkeypatch.setenv("COLUMNS", "300")
    monkeypatch.setattr("sys.stdin", io.StringIO("region=bedroom\nregion=porch\nquit\n"))
    spec = str(UNSYNTH / "unsynth_counter.spec")
    assert main(["synth", "explain", spec]) == 3
    lines = capsys.readouterr().out.splitlines()
    # was: "Start: sensors fire=0 person=0; robot region=p3 radio=0" (a piece of our own numbering)
    assert "Start: sensors fire=0 person=0; robot region=deck radio=0" in lines
    assert "your move> Robot: region=bedroom radio=0" in lines
    assert any(
        line.endswith("violates: [topology] from bedroom go to bedroom or deck, living")
        for line in lines
    )
