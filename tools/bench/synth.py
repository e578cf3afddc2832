"""Benchmark: fprimepy's GR(1) engine against omega's, game by game, on the corpus.

    .venv/bin/python tools/bench/synth.py [--games PATTERN] [--reps N] [--timeout S]

Each (game, tool, repetition) runs in its own process, one at a time, round robin: for each
repetition every game in turn, fprimepy then omega on even repetitions, omega then fprimepy on odd
ones (``--reps``, default and minimum 3), so each ratio compares runs made back to back on the
same machine, and a drift of its speed hits both sides alike. A ratio is always ours / omega of
the medians: below 1 is faster.

What is timed (BDD construction excluded on both sides: each builds the same JSON game with the
same formula builder, fprimepy into its own manager, omega into an ``omega.symbolic.temporal.
Automaton`` on dd.cudd with ``qinit = '\\A \\E'``, ``moore = False``, ``plus_one = False``: slugs's
semantics, as in ``reference/synthesis.md``):

* ``solve`` (every game; ``solve_s``, ``omega_solve_s``, ``ratio``): the fixpoint and the verdict.
  fprimepy: ``solve(game, early_exit=False)``, its ``stats.solve_s``. Early exit is turned OFF for
  the comparison: by default fprimepy stops as soon as ``Z`` loses an initial state, which on an
  unrealizable game skips most of the fixpoint that omega always computes; without it both compute
  the whole ``nu Z`` (on a realizable game the option changes nothing). The default's time is
  shown beside, as ``early_exit_s``, for unrealizable games; it is not compared. omega:
  ``gr1.solve_streett_game`` + ``gr1.is_realizable``.
* ``strategy`` (realizable games where both finish; ``strategy_s``, ``omega_strategy_s``,
  ``strategy_ratio``): the symbolic strategy from the fixpoint's iterates. fprimepy:
  ``Solution.symbolic_strategy()`` (per goal, slugs's first-match cases ``(when, target)``, the
  form its controllers and its explicit enumeration use); omega: ``gr1.make_streett_transducer``
  (one relation with a goal counter, and its initial condition). Both are each tool's own complete
  symbolic strategy, but omega's is one relation and fprimepy's cases are lighter, so:
* ``relation`` (same games; ``strategy_relation_s`` = ``strategy_s`` + ``relation_s``,
  ``relation_ratio``): fprimepy's cases and then its relations, one per goal within both players'
  safety (``SymbolicStrategy.moves``, what a dump writes), the artifact closest to omega's
  transducer, against the same omega transducer.
* fprimepy's strategies (first repetition only, no omega counterpart), both deterministic:
  the explicit one (``explicit_states``, ``explicit_s``): ``Solution.strategy()`` as fprimepy
  computes it, capped at ``--max-states`` states and ``--max-transitions`` transitions, a budget
  of enumerated work rather than seconds, so that it is the same on every machine, however
  loaded (past the cap null, and the row's notes say so); the symbolic one the executor can run
  instead (``symbolic_states``, ``symbolic_s``, ``symbolic_verified``):
  ``Solution.controller()``, its reachable states counted on BDDs and checked by
  ``verify_symbolic``. ``states`` is the explicit count when there is one, else the symbolic one
  (``strategy`` says which): what ``fprimepy generate`` would run. Measured: grid 16x16 1,541
  explicit states (slugs 3,173), GenBuf 5 6,855 (slugs 7,553), AMBA 2 18,871 in 65-210 s by load
  (slugs 22,506); GenBuf 10 passes the 25,000 states of the default cap (more than 179,693
  states at 5 M transitions; slugs's explodes too) and runs symbolically: 543,723 states, built
  in about a second.
* slugs, only if a ``slugs`` executable is on PATH (never required): ``slugs GAME.slugsin``
  (without a strategy option slugs decides realizability only) as a whole process (parsing and
  BDD build included, so a little in slugs's disfavour), against fprimepy's ``build_s +
  solve_s``; in the round robin after omega. A run that prints no verdict is not compared: the
  row's notes quote what slugs said.

Headlines: ``solve_ratio_geomean``, the geometric mean of the per-game solve ratios (each game
counts alike, however long it runs), ``strategy_ratio_geomean`` and ``relation_ratio_geomean``.
Target: each below 1 (fprimepy faster than omega on the same BDD library).

The default games are a representative subset that keeps a default run within a few minutes on a
2-core machine (about 6 minutes, half of it the explicit strategies of AMBA 2 and GenBuf 10):
every family (AMBA 1 and 2, GenBuf 5 and 10, the grids 4x4, 8x8, 16x16, and the unrealizable
grid), without AMBA 3 and GenBuf 20. There, one omega process of
AMBA 3 took 66 s to solve and 324 s for its transducer, and fprimepy's explicit enumeration of
GenBuf 20 overran its 20 s budget to 123 s, so three repetitions of the whole corpus take well
over half an hour. ``--games '*'`` runs it all (with a larger ``--timeout`` for AMBA 3's
transducer: a process past the timeout keeps what it printed, and its row says so).

The LAST line printed is the JSON summary (``harness.print_summary``)::

    {"bench": "synth", "reps": 3, "load": {...}, "figures": {"solve/GAME": {"baseline": omega,
     "ours": fprimepy, "ratio": .., ...}, "strategy/GAME": {...}}, "solve_ratio_geomean": G,
     "strategy_ratio_geomean": S, "relation_ratio_geomean": R, "results": [{"game",
     "realizable", "solve_s", "omega_solve_s", "ratio", "states", "strategy", "strategy_s",
     "omega_strategy_s", "strategy_ratio", ...}, ...]}
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import math
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for extra in (str(ROOT), str(HERE)):
    if extra not in sys.path:
        sys.path.insert(0, extra)

from harness import Comparison, Load, add_reps_argument, print_summary  # noqa: E402

from tests.shared import shared_path, where  # noqa: E402

CORPUS = shared_path("corpus", "gr1")

DEFAULT_GAMES = (
    "amba_ahb_realizable_amba_ahb_1",
    "amba_ahb_realizable_amba_ahb_2",
    "gen_buf_realizable_5_genbuf",
    "gen_buf_realizable_10_genbuf",
    "grid_4x4_k2",
    "grid_4x4_k2_unreal",
    "grid_8x8_k2",
    "grid_16x16_k2",
)
"""The default subset (see the module's docstring); ``--games '*'`` for every game."""

TOOLS = ("fprimepy", "omega")


# ------------------------------------------------------------------ workers (one process each)
def _emit(**row: Any) -> None:
    print(json.dumps(row), flush=True)


def _worker_fprimepy(name: str, explicit: bool, max_states: int, max_transitions: int) -> None:
    from fprimepy.synth import read_slugsin, solve

    game = read_slugsin(CORPUS / f"{name}.slugsin")
    solution = solve(game, early_exit=False)
    _emit(
        realizable=solution.realizable,
        solve_s=solution.stats.solve_s,
        build_s=solution.stats.build_s,
        backend=solution.backend,
        rounds=solution.stats.rounds,
        cpre_calls=solution.stats.cpre_calls,
    )
    if not solution.realizable:
        default = solve(game)  # early exit on, as fprimepy runs by default
        _emit(early_exit_s=default.stats.solve_s, early_exit=default.stats.early_exit)
        return
    start = time.perf_counter()
    strategy = solution.symbolic_strategy()
    _emit(strategy_s=time.perf_counter() - start)
    start = time.perf_counter()
    strategy.moves  # noqa: B018 (the per-goal relations, built on first use)
    _emit(relation_s=time.perf_counter() - start)
    if not explicit:
        return
    from fprimepy.verify import verify_symbolic

    start = time.perf_counter()
    controller = solution.controller()
    symbolic_s = time.perf_counter() - start
    verified = verify_symbolic(game, controller).ok
    _emit(symbolic_s=symbolic_s, symbolic_states=len(controller), symbolic_verified=verified)
    start = time.perf_counter()
    try:
        automaton = solution.strategy(max_states=max_states, max_transitions=max_transitions)
        states: int | None = len(automaton)
    except OverflowError:
        states = None
    _emit(explicit_s=time.perf_counter() - start, explicit_states=states)


def _worker_omega(path: Path, semantics: str = "standard") -> None:
    """omega on the JSON game ``path``: ``qinit`` ``\\A \\E`` (standard: slugs's default) or
    ``\\A \\A`` (robotics: every state satisfying both initial conditions must win)."""
    import dd.cudd
    from omega.games import gr1
    from omega.symbolic.temporal import Automaton

    from fprimepy.logic.game import Part
    from fprimepy.synth import read_game_json
    from fprimepy.synth.backend import Backend
    from fprimepy.synth.symbolic import FormulaBuilder, conjoin

    game = read_game_json(path)
    start = time.perf_counter()
    aut = Automaton()
    aut.declare_variables(**{v: "bool" for v in (*game.env_vars, *game.sys_vars)})
    aut.varlist["env"] = list(game.env_vars)
    aut.varlist["sys"] = list(game.sys_vars)
    build = FormulaBuilder(Backend(name="cudd", bdd=aut.bdd, module=dd.cudd))

    def part(key: Part) -> Any:
        return conjoin([build.build(c.formula) for c in game.part(key)], aut.true)

    aut.init["env"] = part("env_init")
    aut.init["sys"] = part("sys_init")
    if semantics == "robotics":  # omega's \A \A asks for TRUE as the system's initial condition
        aut.init["env"] = aut.init["env"] & aut.init["sys"]
        aut.init["sys"] = aut.true
    aut.action["env"] = part("env_safety")
    aut.action["sys"] = part("sys_safety")
    aut.win["<>[]"] = [~build.build(c.formula) for c in game.env_liveness] or [aut.false]
    aut.win["[]<>"] = [build.build(c.formula) for c in game.sys_liveness] or [aut.true]
    aut.qinit = r"\A \A" if semantics == "robotics" else r"\A \E"
    aut.moore = False
    aut.plus_one = False
    build_s = time.perf_counter() - start
    start = time.perf_counter()
    z, yij, xijk = gr1.solve_streett_game(aut)
    realizable = bool(gr1.is_realizable(z, aut))
    seconds = time.perf_counter() - start
    _emit(omega_solve_s=seconds, omega_realizable=realizable, omega_build_s=build_s)
    if realizable:
        start = time.perf_counter()
        gr1.make_streett_transducer(z, yij, xijk, aut)
        _emit(omega_strategy_s=time.perf_counter() - start)


def _run_slugs(slugs: str, name: str, timeout: float) -> tuple[dict[str, Any], bool]:
    """slugs as a whole process: its wall time and its verdict."""
    start = time.perf_counter()
    try:
        done = subprocess.run(
            [slugs, str(CORPUS / f"{name}.slugsin")],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return {}, True
    seconds = time.perf_counter() - start
    text = done.stdout + done.stderr
    verdict = re.search(r"RESULT: Specification is (un)?realizable", text)
    if verdict is None:  # it did not solve the game: no time to compare
        last = text.strip().splitlines()[:2]
        return {"slugs_error": " ".join(last)[:200] or f"exit {done.returncode}"}, False
    return {"slugs_s": seconds, "slugs_realizable": verdict.group(1) is None}, False


def _run(args: list[str], timeout: float) -> tuple[dict[str, Any], bool]:
    """Merge the JSON lines a worker printed; the flag says whether it timed out."""
    command = [sys.executable, __file__, "--worker", *args]
    try:
        done = subprocess.run(
            command, capture_output=True, text=True, timeout=timeout, cwd=ROOT, check=False
        )
        out, timed_out = done.stdout, False
    except subprocess.TimeoutExpired as exc:
        raw = exc.stdout or b""
        out = raw.decode() if isinstance(raw, bytes) else raw
        timed_out = True
    merged: dict[str, Any] = {}
    for line in out.splitlines():
        if line.startswith("{"):
            merged.update(json.loads(line))
    return merged, timed_out


# ------------------------------------------------------------------ the round robin
def _values(rows: list[dict[str, Any]], key: str) -> list[float]:
    return [float(r[key]) for r in rows if isinstance(r.get(key), int | float)]


def _median(values: list[float]) -> float | None:
    return float(f"{statistics.median(values):.4g}") if values else None


def _geomean(ratios: list[float]) -> float | None:
    ratios = [r for r in ratios if r > 0]
    if not ratios:
        return None
    return float(f"{math.exp(statistics.fmean(math.log(r) for r in ratios)):.4g}")


def _comparison(rows: list[dict[str, Any]], ours: str, theirs: str) -> Comparison | None:
    """The repetitions where both sides finished (``None`` if there is none)."""
    pairs = [
        (float(r[theirs]), float(r[ours]))
        for r in rows
        if isinstance(r.get(ours), int | float) and isinstance(r.get(theirs), int | float)
    ]
    if not pairs:
        return None
    return Comparison("s", tuple(b for b, _ in pairs), tuple(o for _, o in pairs))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    parser.add_argument(
        "--games",
        metavar="PATTERN",
        help="glob over the corpus's game names ('*': all; default: a representative subset)",
    )
    add_reps_argument(parser)
    parser.add_argument("--timeout", type=float, default=400.0, help="seconds per process")
    parser.add_argument("--max-states", type=int, default=25000)
    parser.add_argument(
        "--max-transitions",
        type=int,
        default=2_000_000,
        help="explicit enumeration budget, with --max-states (AMBA 2: 18,871 states, 1,361,792 "
        "transitions; GenBuf 10 passes 25,000 states first)",
    )
    args = parser.parse_args()
    if args.worker:
        tool, name = args.worker[0], args.worker[1]
        if tool == "fprimepy":
            explicit, max_states, max_transitions = args.worker[2:5]
            _worker_fprimepy(name, explicit == "1", int(max_states), int(max_transitions))
        elif tool == "omega-file":  # tools/bench/scale.py's baseline: a JSON export, a semantics
            _worker_omega(Path(name), args.worker[2])
        else:
            _worker_omega(CORPUS / f"{name}.json")
        return
    if args.reps < 3:
        parser.error(f"--reps: at least 3 interleaved repetitions, not {args.reps}")
    if not CORPUS.is_dir():
        sys.exit(f"no GR(1) corpus: corpus/gr1 of the shared folder, looked for in {where()}")
    corpus = sorted(p.stem for p in CORPUS.glob("*.slugsin"))
    if args.games is None:
        names = [n for n in DEFAULT_GAMES if n in corpus]
    else:
        names = [n for n in corpus if fnmatch.fnmatchcase(n, args.games)]
    if not names:
        sys.exit(f"no game of {CORPUS} matches {args.games!r}")
    slugs = shutil.which("slugs")
    tools = (*TOOLS, "slugs") if slugs else TOOLS
    runs: dict[str, list[dict[str, Any]]] = {n: [] for n in names}
    notes: dict[str, set[str]] = {n: set() for n in names}
    load_start = Load.now()
    for rep in range(args.reps):
        for name in names:
            row: dict[str, Any] = {}
            for tool in tools if rep % 2 == 0 else tools[::-1]:
                if tool == "fprimepy":
                    explicit = "1" if rep == 0 else "0"
                    worker = [tool, name, explicit, str(args.max_states)]
                    out, late = _run([*worker, str(args.max_transitions)], args.timeout)
                elif tool == "omega":
                    out, late = _run([tool, name], args.timeout)
                else:
                    assert slugs is not None
                    out, late = _run_slugs(slugs, name, args.timeout)
                if late:
                    notes[name].add(f"{tool} > {args.timeout:g} s (a process timed out)")
                row |= out
            runs[name].append(row)
            print(f"rep {rep + 1}/{args.reps} {name}: {json.dumps(row)}", file=sys.stderr)
    comparisons: dict[str, Comparison] = {}
    results = []
    for name in names:
        rows = runs[name]
        first = rows[0]
        realizable = first.get("realizable")
        omega_real = first.get("omega_realizable")
        if omega_real is not None and omega_real != realizable:
            notes[name].add("VERDICTS DIFFER (fprimepy, omega)")
        if "slugs_realizable" in first and first["slugs_realizable"] != realizable:
            notes[name].add("VERDICTS DIFFER (fprimepy, slugs)")
        if "slugs_error" in first:
            notes[name].add(f"slugs gave no verdict: {first['slugs_error']}")
        if realizable and "explicit_s" in first and first.get("explicit_states") is None:
            notes[name].add(
                f"explicit strategy > {args.max_states} states or > {args.max_transitions} transitions"
                " (not enumerated: it explodes); states: the symbolic strategy's"
            )
        if realizable and first.get("symbolic_verified") is False:
            notes[name].add("THE SYMBOLIC STRATEGY FAILED VERIFICATION")
        result: dict[str, Any] = {"game": name, "realizable": realizable}
        for r in rows:
            if isinstance(r.get("strategy_s"), float) and isinstance(r.get("relation_s"), float):
                r["strategy_relation_s"] = r["strategy_s"] + r["relation_s"]
        for figure, ours, theirs, ratio in (
            ("solve", "solve_s", "omega_solve_s", "ratio"),
            ("strategy", "strategy_s", "omega_strategy_s", "strategy_ratio"),
            ("relation", "strategy_relation_s", "omega_strategy_s", "relation_ratio"),
        ):
            c = _comparison(rows, ours, theirs)
            result[ours] = _median(_values(rows, ours))
            result[theirs] = _median(_values(rows, theirs))
            result[ratio] = None if c is None or c.ratio is None else float(f"{c.ratio:.4g}")
            if c is not None:
                comparisons[f"{figure}/{name}"] = c
                if len(c.ours_runs) < args.reps:
                    notes[name].add(f"{figure}: {len(c.ours_runs)} of {args.reps} runs finished")
        result["relation_s"] = _median(_values(rows, "relation_s"))
        explicit_states = first.get("explicit_states") if realizable else None
        symbolic_states = first.get("symbolic_states") if realizable else None
        # the strategy the executor would run: the explicit one when it was enumerated
        result["states"] = explicit_states if explicit_states is not None else symbolic_states
        result["strategy"] = (
            None if result["states"] is None else "explicit" if explicit_states else "symbolic"
        )
        result["explicit_states"] = explicit_states
        result["symbolic_states"] = symbolic_states
        result["symbolic_verified"] = first.get("symbolic_verified") if realizable else None
        result["symbolic_s"] = _median(_values(rows[:1], "symbolic_s"))
        result["explicit_s"] = _median(_values(rows[:1], "explicit_s"))
        result["build_s"] = _median(_values(rows, "build_s"))
        result["omega_build_s"] = _median(_values(rows, "omega_build_s"))
        if realizable is False:
            result["early_exit_s"] = _median(_values(rows, "early_exit_s"))
        if slugs:
            for r in rows:
                if "solve_s" in r and "build_s" in r:
                    r["fprimepy_process_s"] = r["build_s"] + r["solve_s"]
            c = _comparison(rows, "fprimepy_process_s", "slugs_s")
            result["slugs_s"] = _median(_values(rows, "slugs_s"))
            result["slugs_ratio"] = None if c is None or c.ratio is None else round(c.ratio, 4)
            if c is not None:
                comparisons[f"slugs/{name}"] = c
        result["notes"] = sorted(notes[name])
        results.append(result)
    _print_table(results)
    extra: dict[str, Any] = {
        "solve_ratio_geomean": _geomean([r["ratio"] for r in results if r["ratio"]]),
        "strategy_ratio_geomean": _geomean(
            [r["strategy_ratio"] for r in results if r["strategy_ratio"]]
        ),
        "relation_ratio_geomean": _geomean(
            [r["relation_ratio"] for r in results if r["relation_ratio"]]
        ),
    }
    if slugs:
        extra["slugs_ratio_geomean"] = _geomean(
            [r["slugs_ratio"] for r in results if r.get("slugs_ratio")]
        )
    print(
        f"geometric mean of ours / omega: solve {extra['solve_ratio_geomean']}, "
        f"strategy {extra['strategy_ratio_geomean']}, strategy with relations "
        f"{extra['relation_ratio_geomean']} (below 1: fprimepy faster)"
    )
    print_summary(
        "synth",
        comparisons,
        load_start,
        args.reps,
        **extra,
        games=names,
        early_exit="off for solve_s (the whole fixpoint, as omega); early_exit_s: default",
        results=results,
    )


def _print_table(results: list[dict[str, Any]]) -> None:
    def show(v: Any) -> str:
        return "-" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))

    columns = (
        ("game", "game"),
        ("real", "realizable"),
        ("solve_s", "solve_s"),
        ("omega_s", "omega_solve_s"),
        ("ratio", "ratio"),
        ("strategy_s", "strategy_s"),
        ("omega_strat_s", "omega_strategy_s"),
        ("strat_ratio", "strategy_ratio"),
        ("+relation_s", "strategy_relation_s"),
        ("rel_ratio", "relation_ratio"),
        ("states", "states"),
    )
    print(" | ".join(title for title, _ in columns))
    for r in results:
        print(" | ".join(show(r.get(key)) for _, key in columns))


if __name__ == "__main__":
    main()
