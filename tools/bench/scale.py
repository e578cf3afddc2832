"""Scale: what a user with a big map pays, phase by phase, on N x N grid maps.

    .venv/bin/python tools/bench/scale.py [--sizes 5,10,20,30] [--timeout 300] [--changes 100]
                                          [--patrol auto|all|third] [--max-states 1000000]
                                          [--strategy auto|explicit|symbolic] [--reps 3]
                                          [--keep DIR]

For each N a mission project is written into a temporary folder: a map of N x N disjoint 10 m
squares ``r_I_J`` (``I`` the row, ``J`` the column), the options that make big maps practical
(``decompose: false``, ``convexify: false``, ``region_encoding: binary``, ``semantics:
robotics``), three sensors with their reactions (``Do alarm if and only if you are sensing fire``,
``Do light ... dark``, ``Do greet ... person`` and ``If you are sensing person then stay there``
with the assumption ``Infinitely often not person``), one obstacle cell in the middle that is
always avoided (``Always not r_M_M``, a sentence, not a map obstacle) and a patrol: ``Visit all
cells``, where ``cells`` is every region but the obstacle (``--patrol all``) or every third one of
them (``--patrol third``). The default ``--patrol auto`` is ``all`` below N = 30 and ``third``
from N = 30 on (the full N = 30 patrol, 899 goals, is not run by default). Each result says which
in ``patrol`` and ``goals``.

Every phase runs the real CLI in a child process, as a user would (``fprimepy`` of the
virtualenv), and is timed on the wall clock; each child's peak RSS comes from ``os.wait4``
(per child, not the running maximum of ``RUSAGE_CHILDREN``):

* ``compile_s``: ``fprimepy spec check PROJECT`` (load, parse, lower to the GR(1) game);
* ``export_s``: ``fprimepy spec compile PROJECT --format slugsin -o FILE``;
* ``realizability_s``: ``fprimepy synth PROJECT --realizability-only``; and the figure
  ``realizability/nN`` (``--reps`` interleaved repetitions, :func:`harness.compare`): that command
  as a whole process against a baseline also run as a whole process: ``slugs
  --sysInitRoboticsSemantics`` on the slugsin export when a ``slugs`` is on PATH, else omega
  (``tools/bench/synth.py``'s worker, ``qinit = \\A \\A``: the robotics semantics) on the JSON
  export, which starts from the compiled game (no map, no parsing) and so is favoured;
* ``slugsin_realizability_s``: ``fprimepy synth --slugsin FILE --realizability-only --semantics
  robotics`` (a .slugsin carries no semantics, so the project's is given); ``slugsin_roundtrip``
  is true when both answers (exit 0 realizable, 3 unrealizable) agree; ``slugs_s`` times a
  ``slugs`` executable on the export when one is on PATH (normally not: null);
* ``synth_s``: ``fprimepy synth PROJECT -o strategy.aut --max-states M`` (the explicit strategy
  and its independent verification; with ``--strategy symbolic``, ``--symbolic FILE``: the
  symbolic one and its check on BDDs); ``states`` is the strategy's size it prints;
* ``generate_s``: ``fprimepy generate PROJECT -d DIR --strategy S`` into a fresh folder (so no
  strategy is reused): compile, synthesis, verification and the files written; ``strategy``
  says which kind was asked for (``--strategy``, default ``auto``);
* ``startup_s``: from launching ``fprimepy run DIR/topology.yaml --serve 127.0.0.1:0 --autostart
  0`` to its ``ground link: serving on`` line; ``running_s``: to the executor's ``INIT_SUCC``
  event (the strategy is executing); the child is then stopped with SIGTERM;
* ``reaction_median_ms`` / ``reaction_p99_ms``: the approach of ``tools/bench/reaction.py``, in
  a child process of this script (``--reaction-child DIR``): the generated deployment in-process
  on the real clock, ``fire`` toggled ``--changes`` times through ``envManager.set_sensor``, each
  delay from just before the change to the executor's first start/stop command to an action or to
  Move; ``reaction_rss_mb`` is that child's peak RSS (deployment plus the strategy in memory).

``total_s`` = ``generate_s + startup_s``: from the specification to a deployment serving, what a
user runs (``fprimepy generate`` compiles, synthesizes and verifies itself). ``peak_rss_mb`` is
the largest peak RSS of the children of that size; ``rss_mb`` gives it per phase. A phase that
fails or exceeds ``--timeout`` seconds gives null and a line in ``notes``, never a crash.

Measured on the 2-core machine, quiet (load 0.6-1.1), 2026-12-17, with slugs built from its
public source on PATH (so ``realizability/nN`` is against slugs):

=====  =====  =======  =======  ======  =======  ===============  ===============  ========
N      goals  compile  realiz.  states  total_s  reaction median  against slugs    strategy
=====  =====  =======  =======  ======  =======  ===============  ===============  ========
20     399    2.8 s    5.7 s    6,401   28.3 s   0.31 ms          5.2 / 11.5 s     auto
20     399    3.7 s    5.1 s    6,401   25.8 s   0.70 ms          4.5 / 9.8 s      symbolic
30     300    2.4 s    6.1 s    13,457  57.7 s   0.41 ms          5.8 / 11.2 s     auto
=====  =====  =======  =======  ======  =======  ===============  ===============  ========

(With the test suite beside it, load 2-4: N = 20 46.1 s in all, N = 30 61.4 s; before the
verifier's and the enumeration's rework: 145.8 s and 270.6 s.)

The issue's targets: N = 20 ``total_s`` under 60 s and ``reaction_median_ms`` under 5; N = 30
present. Before the JSON the growth of each phase between consecutive sizes is printed; the last
line is one JSON object: ``{"bench": "scale", "results": [{"n": ..., "regions": ...}, ...]}``.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from harness import Comparison, Load, add_reps_argument, compare, print_summary  # noqa: E402

VENV_BIN = Path(sys.executable).parent
FPRIMEPY = str(VENV_BIN / "fprimepy") if (VENV_BIN / "fprimepy").exists() else "fprimepy"
SIZES = (5, 10, 20, 30)
AUTO_THIRD_FROM = 30
CELL = 10
NAME = "grid"
SENSORS = ("fire", "dark", "person")
ACTIONS = ("alarm", "light", "greet")

Result = dict[str, Any]


# ---------------------------------------------------------------------------------------------
# the mission


def obstacle(n: int) -> str:
    return f"r_{n // 2}_{n // 2}"


def write_project(folder: Path, n: int, patrol: str) -> tuple[Path, int, int]:
    """Write ``grid.yaml``, ``map.yaml`` and ``spec.txt``; return the project, regions, goals."""
    folder.mkdir(parents=True, exist_ok=True)
    lines = [
        f"description: a {n} x {n} grid of {CELL} m squares (tools/bench/scale.py)",
        "units: m",
        f"boundary: [[0, 0], [{n * CELL}, 0], [{n * CELL}, {n * CELL}], [0, {n * CELL}]]",
        "regions:",
    ]
    names = []
    for i in range(n):
        for j in range(n):
            x, y = j * CELL, i * CELL
            name = f"r_{i}_{j}"
            names.append(name)
            lines.append(
                f"  - {{name: {name}, points: [[{x}, {y}], [{x + CELL}, {y}], "
                f"[{x + CELL}, {y + CELL}], [{x}, {y + CELL}]]}}"
            )
    (folder / "map.yaml").write_text("\n".join(lines) + "\n")
    blocked = obstacle(n)
    cells = [r for r in names if r != blocked]
    if patrol == "third":
        cells = cells[::3]
    spec = [
        "Env starts with false",
        "Robot starts in r_0_0 with false",
        "Infinitely often not person",
        "Do alarm if and only if you are sensing fire",
        "Do light if and only if you are sensing dark",
        "Do greet if and only if you are sensing person",
        "If you are sensing person then stay there",
        f"Always not {blocked}",
        f"Group cells is {', '.join(cells)}",
        "Visit all cells",
    ]
    (folder / "spec.txt").write_text("\n".join(spec) + "\n")
    project = folder / f"{NAME}.yaml"
    project.write_text(
        f"name: {NAME}\n"
        f"description: patrol a {n} x {n} grid avoiding {blocked}, reacting to three sensors\n"
        f"sensors: [{', '.join(SENSORS)}]\n"
        f"actions: [{', '.join(ACTIONS)}]\n"
        "map: map.yaml\n"
        "specification: spec.txt\n"
        "options: {parser: structured, decompose: false, convexify: false, "
        "region_encoding: binary, semantics: robotics}\n"
    )
    return project, len(names), len(cells)


# ---------------------------------------------------------------------------------------------
# children


class Child:
    """One finished (or stopped) child process: exit status, output, wall time, peak RSS."""

    def __init__(self, rc: int | None, out: str, seconds: float, rss_mb: float | None) -> None:
        self.rc, self.out, self.seconds, self.rss_mb = rc, out, seconds, rss_mb
        self.timed_out = False
        self.marks: dict[str, float] = {}

    def tail(self, lines: int = 6) -> str:
        return " | ".join(line for line in self.out.strip().splitlines()[-lines:])


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env.update({"COLUMNS": "250", "NO_COLOR": "1", "PYTHONUNBUFFERED": "1", "TERM": "dumb"})
    return env


def run_child(
    argv: Sequence[str],
    timeout: float,
    cwd: Path,
    marks: dict[str, str] | None = None,
    stop_after: str | None = None,
) -> Child:
    """Run ``argv``, reading its output; with ``marks`` (key: text) record when each text first
    appears; once the ``stop_after`` mark is seen, stop the child (SIGTERM, then SIGKILL after
    10 s). Past ``timeout`` seconds the child is killed and ``timed_out`` set."""
    marks = marks or {}
    start = time.perf_counter()
    proc = subprocess.Popen(
        list(argv),
        cwd=cwd,
        env=_env(),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        errors="replace",
    )
    seen: dict[str, float] = {}
    chunks: list[str] = []
    done = threading.Event()

    def reader() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            now = time.perf_counter() - start
            chunks.append(line)
            for key, text in marks.items():
                if key not in seen and text in line:
                    seen[key] = now
            if stop_after is not None and stop_after in seen and not done.is_set():
                done.set()
        done.set()

    thread = threading.Thread(target=reader, daemon=True)
    thread.start()
    status: int | None = None
    usage: Any = None
    timed_out = False
    stopped_at: float | None = None
    while True:
        pid, wstatus, ru = os.wait4(proc.pid, os.WNOHANG)
        if pid == proc.pid:
            status, usage = wstatus, ru
            break
        elapsed = time.perf_counter() - start
        if stop_after is not None and stop_after in seen and stopped_at is None:
            proc.send_signal(signal.SIGTERM)
            stopped_at = elapsed
        if stopped_at is not None and elapsed - stopped_at > 10:
            proc.kill()
        if elapsed > timeout and not timed_out:
            timed_out = True
            proc.kill()
        time.sleep(0.005)
    seconds = time.perf_counter() - start
    rc = os.waitstatus_to_exitcode(status)
    proc.returncode = rc
    thread.join(5)
    if proc.stdout is not None:
        proc.stdout.close()
    child = Child(rc, "".join(chunks), seconds, usage.ru_maxrss / 1024 if usage else None)
    child.timed_out = timed_out
    child.marks = seen
    return child


# ---------------------------------------------------------------------------------------------
# reaction (in a child: ``--reaction-child DIR``)


async def _reaction(folder: Path, changes: int) -> list[float]:
    """reaction.py's measurement on the grid deployment: seconds from ``set_sensor('fire')`` to
    the executor's first start/stop command to an action or to Move."""
    sys.path.insert(0, str(HERE))
    from reaction import executor_reaction

    return await executor_reaction(folder, NAME, "fire", changes, within=60)


def reaction_child(folder: Path, changes: int) -> None:
    delays = [d * 1000 for d in asyncio.run(_reaction(folder, changes))]
    print(json.dumps({"delays_ms": delays}))


# ---------------------------------------------------------------------------------------------
# one size


def compare_realizability(
    n: int, project: Path, folder: Path, args: argparse.Namespace
) -> tuple[str, Comparison]:
    """``realizability/nN``: ``fprimepy synth PROJECT --realizability-only`` (the whole process:
    start-up, compile, BDD build, fixpoint) against ``slugs --sysInitRoboticsSemantics`` on the
    project's slugsin export when a ``slugs`` is on PATH, else omega (``qinit = \\A \\A``, the
    robotics semantics) on its JSON export, also a whole process (start-up, reading the game,
    BDD build, fixpoint); ``--reps`` interleaved repetitions of each.

    Raises:
        RuntimeError: if a run fails, times out, or the two verdicts differ.
    """
    timeout = float(args.timeout)
    slugs = shutil.which("slugs")
    if slugs is not None:
        game = folder / f"{NAME}.slugsin"
        baseline_argv = [slugs, "--sysInitRoboticsSemantics", str(game)]
    else:
        game = folder / f"{NAME}.json"
        baseline_argv = [
            sys.executable,
            str(HERE / "synth.py"),
            "--worker",
            "omega-file",
            str(game),
            "robotics",
        ]
    exported = run_child(
        [FPRIMEPY, "spec", "compile", str(project), "--format", game.suffix[1:], "-o", str(game)],
        timeout,
        folder,
    )
    if exported.rc != 0:
        raise RuntimeError(f"export for the baseline: exit {exported.rc}: {exported.tail()}")
    verdicts: dict[str, bool] = {}

    def run(side: str, argv: Sequence[str]) -> float:
        child = run_child(argv, timeout, folder)
        if child.timed_out or child.rc not in ((0, 3) if side == "ours" else (0,)):
            raise RuntimeError(f"{side}: exit {child.rc}: {child.tail()}")
        if side == "ours":
            verdict = child.rc == 0
        elif slugs is not None:
            verdict = "Specification is realizable" in child.out
        else:
            verdict = '"omega_realizable": true' in child.out
        if verdicts.setdefault(side, verdict) != verdict:
            raise RuntimeError(f"{side} changed its verdict between repetitions")
        return child.seconds

    name = f"realizability/n{n}"
    ours_argv = [FPRIMEPY, "synth", str(project), "--realizability-only"]
    found = compare(
        {
            name: (
                "s",
                lambda: run("baseline", baseline_argv),
                lambda: run("ours", ours_argv),
            )
        },
        args.reps,
        progress=lambda text: print(f"  n={n} {text}", flush=True),
    )
    if verdicts.get("baseline") != verdicts.get("ours"):
        raise RuntimeError(f"verdicts differ: baseline {verdicts.get('baseline')}, ours {verdicts}")
    return name, found[name]


def measure(
    n: int, args: argparse.Namespace, work: Path, comparisons: dict[str, Comparison]
) -> Result:
    folder = work / f"n{n}"
    patrol = args.patrol if args.patrol != "auto" else ("all" if n < AUTO_THIRD_FROM else "third")
    project, regions, goals = write_project(folder / "project", n, patrol)
    result: Result = {
        "n": n,
        "regions": regions,
        "goals": goals,
        "patrol": patrol,
        "strategy": args.strategy,
        "patrol_is": "every region but the obstacle" if patrol == "all" else "every third region",
        "obstacle": obstacle(n),
    }
    notes: list[str] = []
    rss: dict[str, float | None] = {}
    timeout = float(args.timeout)

    def phase(key: str, argv: Sequence[str], ok: Sequence[int] = (0,), **kw: Any) -> Child | None:
        print(f"  n={n} {key} ...", flush=True)
        child = run_child(argv, timeout, folder, **kw)
        (folder / f"{key}.log").write_text(child.out)
        rss[key] = round(child.rss_mb, 1) if child.rss_mb is not None else None
        if child.timed_out:
            notes.append(f"{key}: timed out after {timeout:g} s")
            result[key] = None
            return None
        if child.rc not in ok:
            notes.append(f"{key}: exit {child.rc}: {child.tail()}")
            result[key] = None
            return None
        result[key] = round(child.seconds, 3)
        print(f"  n={n} {key} = {child.seconds:.2f} s (rss {rss[key]} MB)", flush=True)
        return child

    fp = FPRIMEPY
    phase("compile_s", [fp, "spec", "check", str(project)])
    slugsin = folder / f"{NAME}.slugsin"
    exported = phase(
        "export_s", [fp, "spec", "compile", str(project), "--format", "slugsin", "-o", str(slugsin)]
    )
    real = phase("realizability_s", [fp, "synth", str(project), "--realizability-only"], (0, 3))
    result["realizable"] = None if real is None else real.rc == 0
    result["realizability_baseline"] = "slugs" if shutil.which("slugs") else "omega"
    try:
        name, comparison = compare_realizability(n, project, folder, args)
        comparisons[name] = comparison
    except RuntimeError as error:
        notes.append(f"realizability comparison: {error}")
    result["slugsin_roundtrip"] = None
    result["slugs_s"] = None
    if exported is not None:
        back = phase(
            "slugsin_realizability_s",
            [
                fp,
                "synth",
                "--slugsin",
                str(slugsin),
                "--realizability-only",
                "--semantics",
                "robotics",
            ],
            (0, 3),
        )
        if back is not None and real is not None:
            result["slugsin_roundtrip"] = back.rc == real.rc
            if back.rc != real.rc:
                notes.append(
                    f"slugsin_roundtrip: project exit {real.rc}, slugsin exit {back.rc}: "
                    f"{back.tail()}"
                )
        elif back is None:
            result["slugsin_roundtrip"] = False
        slugs = shutil.which("slugs")
        if slugs is not None:
            phase("slugs_s", [slugs, "--sysInitRoboticsSemantics", str(slugsin)], (0, 1, 10, 20))
    written = (
        ["--symbolic", str(folder / "strategy.bdd.json")]
        if args.strategy == "symbolic"
        else ["-o", str(folder / "strategy.aut")]
    )
    synth = phase(
        "synth_s",
        [fp, "synth", str(project), *written, "--max-states", str(args.max_states)],
    )
    states = re.search(r"strategy: (\d+) states", synth.out) if synth is not None else None
    result["states"] = int(states.group(1)) if states else None
    deployment = folder / "deployment"
    gen = phase(
        "generate_s",
        [fp, "generate", str(project), "-d", str(deployment), "--strategy", args.strategy],
    )
    if gen is not None and result["states"] is None:
        states = re.search(r"strategy: (\d+) states", gen.out)
        result["states"] = int(states.group(1)) if states else None
    result.update(startup_s=None, running_s=None, total_s=None)
    result.update(reaction_median_ms=None, reaction_p99_ms=None, reaction_answered=None)
    if gen is not None:
        run = run_child(
            [
                fp,
                "run",
                str(deployment / "topology.yaml"),
                "--serve",
                "127.0.0.1:0",
                "--autostart",
                "0",
                "--duration",
                str(int(timeout)),
            ],
            timeout,
            folder,
            marks={"startup_s": "ground link: serving on", "running_s": "INIT_SUCC"},
            stop_after="running_s",
        )
        rss["startup_s"] = round(run.rss_mb, 1) if run.rss_mb is not None else None
        (folder / "run.log").write_text(run.out)
        for key in ("startup_s", "running_s"):
            if key in run.marks:
                result[key] = round(run.marks[key], 3)
            else:
                timed = " (timed out)" if run.timed_out else ""
                notes.append(f"{key}: not reached{timed}, exit {run.rc}: {run.tail()}")
        if result["startup_s"] is not None:
            result["total_s"] = round(result["generate_s"] + result["startup_s"], 3)
        print(f"  n={n} startup_s = {result['startup_s']} running_s = {result['running_s']}")
        print(f"  n={n} reaction ...", flush=True)
        react = run_child(
            [
                sys.executable,
                __file__,
                "--reaction-child",
                str(deployment),
                "--changes",
                str(args.changes),
            ],
            timeout,
            folder,
        )
        rss["reaction"] = round(react.rss_mb, 1) if react.rss_mb is not None else None
        (folder / "reaction.log").write_text(react.out)
        last = react.out.strip().splitlines()[-1:] if react.rc == 0 else []
        try:
            delays: list[float] = json.loads(last[0])["delays_ms"] if last else []
        except (ValueError, KeyError):
            delays = []
        if delays:
            sys.path.insert(0, str(HERE))
            from reaction import p99

            result["reaction_median_ms"] = round(statistics.median(delays), 3)
            result["reaction_p99_ms"] = round(p99(delays), 3)
            result["reaction_answered"] = f"{len(delays)}/{args.changes}"
        else:
            timed = " (timed out)" if react.timed_out else ""
            notes.append(f"reaction: no measurement{timed}, exit {react.rc}: {react.tail()}")
    result["total_is"] = "generate_s + startup_s"
    known = [v for v in rss.values() if v is not None]
    result["peak_rss_mb"] = max(known) if known else None
    result["reaction_rss_mb"] = rss.get("reaction")
    result["rss_mb"] = rss
    result["notes"] = notes
    return result


# ---------------------------------------------------------------------------------------------
# report

GROWTH_KEYS = (
    "compile_s",
    "export_s",
    "realizability_s",
    "slugsin_realizability_s",
    "synth_s",
    "generate_s",
    "startup_s",
    "running_s",
    "total_s",
    "states",
    "reaction_median_ms",
    "reaction_p99_ms",
    "peak_rss_mb",
)


def growth(results: Sequence[Result]) -> list[str]:
    """One line per phase: its value at each size and the ratio between consecutive sizes."""
    lines = []
    for key in GROWTH_KEYS:
        values = [r.get(key) for r in results]
        cells = []
        for k, (r, v) in enumerate(zip(results, values, strict=True)):
            text = f"n={r['n']}: {'-' if v is None else v}"
            prev = values[k - 1] if k else None
            if k and isinstance(v, int | float) and isinstance(prev, int | float) and prev > 0:
                text += f" (x{v / prev:.2f})"
            cells.append(text)
        lines.append(f"{key:>24}  " + ", ".join(cells))
    return lines


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--sizes", default=",".join(map(str, SIZES)), help="N of the N x N maps")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per phase")
    parser.add_argument("--changes", type=int, default=100, help="sensor changes for reaction")
    parser.add_argument(
        "--patrol",
        choices=("auto", "all", "third"),
        default="auto",
        help=f"the regions visited: auto is all below N = {AUTO_THIRD_FROM}, third from it on",
    )
    parser.add_argument("--max-states", type=int, default=1_000_000, help="for synth_s")
    parser.add_argument(
        "--strategy",
        choices=("auto", "explicit", "symbolic"),
        default="auto",
        help="the strategy fprimepy generate writes (and synth_s computes: symbolic with "
        "--symbolic), so that the executor's reaction is measured on either kind",
    )
    parser.add_argument("--keep", metavar="DIR", help="write the projects here and keep them")
    parser.add_argument("--reaction-child", metavar="DIR", help=argparse.SUPPRESS)
    add_reps_argument(parser)
    args = parser.parse_args(argv)
    if args.reaction_child:
        reaction_child(Path(args.reaction_child), args.changes)
        return
    try:
        sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    except ValueError:
        parser.error(f"--sizes is a comma-separated list of integers, not {args.sizes!r}")
    if not sizes or min(sizes) < 2:
        parser.error("--sizes: every N is at least 2")
    if args.reps < 3:
        parser.error(f"--reps: at least 3 interleaved repetitions, not {args.reps}")
    load_start = Load.now()
    results: list[Result] = []
    comparisons: dict[str, Comparison] = {}
    with tempfile.TemporaryDirectory(prefix="fprimepy-scale-") as tmp:
        work = Path(args.keep) if args.keep else Path(tmp)
        for n in sizes:
            try:
                results.append(measure(n, args, work, comparisons))
            except Exception as error:  # a broken size is a note, never a crash
                results.append({"n": n, "regions": n * n, "notes": [f"bench error: {error!r}"]})
            print(json.dumps(results[-1]), flush=True)
    print()
    print(
        f"growth between consecutive sizes (patrol: {args.patrol}; total_s = generate + startup):"
    )
    for line in growth(results):
        print(line)
    for r in results:
        for note in r.get("notes", []):
            print(f"note n={r['n']}: {note}")
    print_summary("scale", comparisons, load_start, args.reps, patrol=args.patrol, results=results)


if __name__ == "__main__":
    main()
