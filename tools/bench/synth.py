"""Benchmark: fprimepy's GR(1) engine against omega's, on every game of the corpus.

    .venv/bin/python tools/bench/synth.py [--games PATTERN] [--reps N] [--timeout S]

Each (game, tool, repetition) runs in its own process, one at a time, round robin (fprimepy, then
omega, for each game), so every ratio compares runs made back to back on the same machine.

* fprimepy: ``read_slugsin`` -> ``solve`` (``solve_s`` = the fixpoint, BDD build excluded) ->
  ``Solution.strategy()`` (``strategy_s`` = symbolic strategy + explicit automaton; ``states``).
  Explicit strategies are capped at ``--max-states`` states and ``--strategy-seconds`` of
  enumeration: past the cap (GenBuf 10/20, AMBA 2-3, whose explicit strategies explode in slugs
  and omega too) ``states`` and ``strategy_s`` are null and the row's ``notes`` say so.
* omega 0.4.0 (``omega.games.gr1``, same dd.cudd): the JSON game's BDDs built with the same
  formula builder into an ``omega.symbolic.temporal.Automaton`` (``qinit = '\\A \\E'``,
  ``moore = False``, ``plus_one = False``: slugs's semantics, as in ``reference/synthesis.md``);
  ``omega_solve_s`` = ``solve_streett_game`` + ``is_realizable``.

The LAST line printed is the JSON summary
``{"bench": "synth", "results": [{"game", "realizable", "solve_s", "strategy_s", "states",
"omega_solve_s", ...}, ...]}`` (medians over the repetitions).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tests.shared import shared_path, where  # noqa: E402

CORPUS = shared_path("corpus", "gr1")


def _worker_fprimepy(name: str, max_states: int, max_seconds: float) -> None:
    from fprimepy.synth import read_slugsin, solve

    game = read_slugsin(CORPUS / f"{name}.slugsin")
    solution = solve(game)
    row: dict[str, Any] = {
        "realizable": solution.realizable,
        "solve_s": solution.stats.solve_s,
        "build_s": solution.stats.build_s,
        "backend": solution.backend,
        "rounds": solution.stats.rounds,
        "cpre_calls": solution.stats.cpre_calls,
    }
    print(json.dumps(row), flush=True)
    if not solution.realizable:
        return
    start = time.perf_counter()
    try:
        automaton = solution.strategy(max_states=max_states, max_seconds=max_seconds)
        states: int | None = len(automaton)
    except OverflowError:
        states = None
    print(
        json.dumps({"strategy_s": time.perf_counter() - start, "states": states}),
        flush=True,
    )


def _worker_omega(name: str) -> None:
    import dd.cudd
    from omega.games import gr1
    from omega.symbolic.temporal import Automaton

    from fprimepy.logic.game import Part
    from fprimepy.synth import read_game_json
    from fprimepy.synth.backend import Backend
    from fprimepy.synth.symbolic import FormulaBuilder, conjoin

    game = read_game_json(CORPUS / f"{name}.json")
    aut = Automaton()
    aut.declare_variables(**{v: "bool" for v in (*game.env_vars, *game.sys_vars)})
    aut.varlist["env"] = list(game.env_vars)
    aut.varlist["sys"] = list(game.sys_vars)
    build = FormulaBuilder(Backend(name="cudd", bdd=aut.bdd, module=dd.cudd))

    def part(key: Part) -> Any:
        return conjoin([build.build(c.formula) for c in game.part(key)], aut.true)

    aut.init["env"] = part("env_init")
    aut.init["sys"] = part("sys_init")
    aut.action["env"] = part("env_safety")
    aut.action["sys"] = part("sys_safety")
    aut.win["<>[]"] = [~build.build(c.formula) for c in game.env_liveness] or [aut.false]
    aut.win["[]<>"] = [build.build(c.formula) for c in game.sys_liveness] or [aut.true]
    aut.qinit = r"\A \E"
    aut.moore = False
    aut.plus_one = False
    start = time.perf_counter()
    z, _, _ = gr1.solve_streett_game(aut)
    realizable = gr1.is_realizable(z, aut)
    seconds = time.perf_counter() - start
    print(json.dumps({"omega_solve_s": seconds, "omega_realizable": bool(realizable)}), flush=True)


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


def _median(values: list[float]) -> float | None:
    return round(statistics.median(values), 4) if values else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    parser.add_argument("--games", default="*", help="glob over the corpus's game names")
    parser.add_argument("--reps", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per process")
    parser.add_argument("--max-states", type=int, default=25000)
    parser.add_argument(
        "--strategy-seconds", type=float, default=20.0, help="explicit enumeration budget"
    )
    parser.add_argument("--no-omega", action="store_true")
    args = parser.parse_args()
    if args.worker:
        tool, name = args.worker[0], args.worker[1]
        if tool == "fprimepy":
            _worker_fprimepy(name, int(args.worker[2]), float(args.worker[3]))
        else:
            _worker_omega(name)
        return
    if not CORPUS.is_dir():
        sys.exit(f"no GR(1) corpus: corpus/gr1 of the shared folder, looked for in {where()}")
    names = sorted(p.stem for p in CORPUS.glob(f"{args.games}.slugsin"))
    runs: dict[str, list[dict[str, Any]]] = {n: [] for n in names}
    notes: dict[str, list[str]] = {n: [] for n in names}
    for _ in range(args.reps):
        for name in names:
            worker = ["fprimepy", name, str(args.max_states), str(args.strategy_seconds)]
            ours, ours_late = _run(worker, args.timeout)
            theirs: dict[str, Any] = {}
            if not args.no_omega:
                theirs, theirs_late = _run(["omega", name], args.timeout)
                if theirs_late:
                    notes[name].append(f"omega > {args.timeout:.0f} s")
            if ours_late:
                notes[name].append(f"fprimepy strategy > {args.timeout:.0f} s")
            runs[name].append(ours | theirs)
            print(f"{name}: {json.dumps(ours | theirs)}", file=sys.stderr, flush=True)
    results = []
    for name in names:
        rows = runs[name]

        def values(key: str, rows: list[dict[str, Any]] = rows) -> list[float]:
            return [r[key] for r in rows if isinstance(r.get(key), int | float)]

        states = [r.get("states") for r in rows]
        if any(s is None and r.get("realizable") for s, r in zip(states, rows, strict=True)):
            notes[name].append(
                f"explicit strategy > {args.max_states} states or > {args.strategy_seconds:g} s"
                " (not enumerated: it explodes)"
            )
        realizable = rows[0].get("realizable") if rows else None
        omega_real = rows[0].get("omega_realizable") if rows else None
        if omega_real is not None and omega_real != realizable:
            notes[name].append("VERDICTS DIFFER")
        results.append(
            {
                "game": name,
                "realizable": realizable,
                "solve_s": _median(values("solve_s")),
                "build_s": _median(values("build_s")),
                "strategy_s": _median(values("strategy_s")) if states[0] is not None else None,
                "states": states[0] if realizable else None,
                "omega_solve_s": _median(values("omega_solve_s")),
                "notes": sorted(set(notes[name])),
            }
        )
    _print_table(results)
    print(json.dumps({"bench": "synth", "results": results}))


def _print_table(results: list[dict[str, Any]]) -> None:
    def show(v: Any) -> str:
        return "-" if v is None else (f"{v:.3f}" if isinstance(v, float) else str(v))

    header = ("game", "real", "solve_s", "omega_s", "ratio", "strategy_s", "states")
    print(" | ".join(header))
    total_ours = total_theirs = 0.0
    for r in results:
        ours, theirs = r["solve_s"], r["omega_solve_s"]
        ratio = f"{theirs / ours:.1f}x" if ours and theirs else "-"
        if ours and theirs:
            total_ours += ours
            total_theirs += theirs
        cells = (r["game"], r["realizable"], ours, theirs, ratio, r["strategy_s"], r["states"])
        print(" | ".join(show(c) for c in cells))
    if total_ours:
        print(
            f"total fixpoint: fprimepy {total_ours:.3f} s, omega {total_theirs:.3f} s, "
            f"omega / fprimepy = {total_theirs / total_ours:.2f}x"
        )


if __name__ == "__main__":
    main()
