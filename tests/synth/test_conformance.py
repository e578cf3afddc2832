"""One conformance suite, run on both BDD backends: the verdicts and strategies must not depend on it.

The biggest corpus games run only in ``tools/bench/synth.py``; here the small ones (and, on CUDD,
the medium ones) pin the corpus README's verdicts.
"""

from __future__ import annotations

import pytest

from fprimepy.errors import InputError
from fprimepy.logic import GR1Game
from fprimepy.synth import BACKENDS, build_symbolic, read_game_json, read_slugsin, solve
from tests.synth.synth_helpers import CORPUS, Checker, make_game

HAND_GAMES: dict[str, tuple[GR1Game, bool, bool]] = {
    # name: (game, standard verdict, robotics verdict)
    "door_with_fair_env": (
        make_game(
            "door_open",
            "in_b",
            sys_init="!in_b",
            sys_safety=("(!in_b & in_b') -> door_open'",),
            env_liveness=("door_open",),
            sys_liveness=("in_b", "!in_b"),
        ),
        True,
        True,
    ),
    "door_without_fairness": (
        make_game(
            "door_open",
            "in_b",
            sys_init="!in_b",
            sys_safety=("(!in_b & in_b') -> door_open'",),
            sys_liveness=("in_b", "!in_b"),
        ),
        False,
        False,
    ),
    "trap_at_start": (
        make_game(
            "",
            "trapped at_goal",
            sys_safety=("trapped -> (trapped' & !at_goal')", "!trapped -> !trapped'"),
            sys_liveness=("at_goal",),
        ),
        True,
        False,
    ),
    "copy_input": (
        make_game("x", "y", sys_safety=("y' <-> x'",), env_liveness=("x",), sys_liveness=("y",)),
        True,
        True,
    ),
    "predict_input": (make_game("x", "y", sys_safety=("y <-> x'",)), False, False),
    "transition_goal": (
        # goal on a transition: the light must be switched on infinitely often
        make_game("", "light", sys_liveness=("!light & light'",)),
        True,
        True,
    ),
}

SMALL_CORPUS = {"grid_4x4_k2": True, "grid_4x4_k2_unreal": False}
MEDIUM_CORPUS = {
    "grid_8x8_k2": True,
    "grid_16x16_k2": True,
    "amba_ahb_realizable_amba_ahb_1": True,
    "amba_ahb_realizable_amba_ahb_2": True,
    "gen_buf_realizable_5_genbuf": True,
    "gen_buf_realizable_10_genbuf": True,
}
# amba_ahb_3 (about 4 s) and gen_buf_20 (about 1.5 s) run only in tools/bench/synth.py


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest) -> str:
    name: str = request.param
    return name


@pytest.mark.parametrize("name", sorted(HAND_GAMES))
@pytest.mark.parametrize("semantics", ["standard", "robotics"])
def test_hand_game_verdict(
    name: str, semantics: str, backend: str, check_strategy: Checker
) -> None:
    game, standard, robotics = HAND_GAMES[name]
    solution = solve(game, semantics=semantics, backend=backend)  # type: ignore[arg-type]
    assert solution.backend == backend
    assert solution.realizable == (standard if semantics == "standard" else robotics)
    if solution.realizable:
        check_strategy(game, solution.strategy(), semantics)


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("name", sorted(SMALL_CORPUS))
def test_small_corpus_verdict(name: str, backend: str, check_strategy: Checker) -> None:
    game = read_slugsin(CORPUS / f"{name}.slugsin")
    solution = solve(game, backend=backend)
    assert solution.realizable == SMALL_CORPUS[name]
    if solution.realizable:
        check_strategy(game, solution.strategy(), "standard")


@pytest.mark.usefixtures("corpus")
@pytest.mark.parametrize("name", sorted(MEDIUM_CORPUS))
def test_medium_corpus_verdict_on_cudd(name: str) -> None:
    path = CORPUS / f"{name}.json"
    assert solve(read_game_json(path), backend="cudd").realizable == MEDIUM_CORPUS[name]


@pytest.mark.parametrize(("name", "winning"), [("trap_at_start", 2), ("door_with_fair_env", 4)])
def test_backends_agree_on_the_winning_set(name: str, winning: int) -> None:
    game = HAND_GAMES[name][0]
    counts = []
    for backend_name in BACKENDS:
        solution = solve(game, backend=backend_name, early_exit=False)
        g = solution.symbolic
        counts.append(g.bdd.count(solution.winning, nvars=len(g.unprimed)))
    assert counts == [winning, winning]


@pytest.mark.usefixtures("corpus")
def test_corpus_unrealizable_grid_has_no_winning_state_on_either_backend() -> None:
    game = read_slugsin(CORPUS / "grid_4x4_k2_unreal.slugsin")
    for backend_name in BACKENDS:
        solution = solve(game, backend=backend_name)
        assert solution.winning == solution.symbolic.bdd.false


@pytest.mark.usefixtures("corpus")
def test_reordering_off_gives_the_same_verdict() -> None:
    game = read_slugsin(CORPUS / "amba_ahb_realizable_amba_ahb_1.slugsin")
    assert solve(game, reorder=False).realizable


def test_default_backend_is_cudd_when_importable() -> None:
    assert build_symbolic(make_game("x", "y")).backend.name == "cudd"


def test_unknown_backend_is_an_input_error() -> None:
    with pytest.raises(InputError, match="unknown BDD backend 'sylvan'"):
        solve(make_game("x", "y"), backend="sylvan")


def test_unknown_semantics_is_an_input_error() -> None:
    with pytest.raises(InputError, match="unknown semantics"):
        solve(make_game("x", "y"), semantics="moore")  # type: ignore[arg-type]
