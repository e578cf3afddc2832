"""``solve``: a GR(1) game in, a :class:`Solution` out (verdict, statistics, strategy on demand)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass, field

from rich.console import Console, ConsoleOptions, RenderResult
from rich.table import Table

from fprimepy.errors import FprimepyError, InputError
from fprimepy.logic import Automaton, GR1Game
from fprimepy.logic.symbolic_automaton import SymbolicAutomaton
from fprimepy.synth.backend import Node
from fprimepy.synth.controller import build_controller
from fprimepy.synth.explicit import Preference, enumerate_automaton
from fprimepy.synth.fixpoint import Semantics, WinningRegion, losing_initial_states, solve_fixpoint
from fprimepy.synth.progress import FixpointProgress
from fprimepy.synth.strategy import SymbolicStrategy, build_strategy
from fprimepy.synth.symbolic import SymbolicGame, build_symbolic

__all__ = ("SEMANTICS", "Solution", "SolveStats", "Unrealizable", "solve")

SEMANTICS: tuple[Semantics, ...] = ("standard", "robotics")


class Unrealizable(FprimepyError):
    """Asked for the strategy of an unrealizable game."""


@dataclass
class SolveStats:
    """Figures of one solve: times in seconds, BDD sizes in nodes."""

    build_s: float = 0.0
    solve_s: float = 0.0
    strategy_s: float = 0.0
    rounds: int = 0
    y_steps: int = 0
    x_steps: int = 0
    cpre_calls: int = 0
    early_exit: bool = False
    winning_nodes: int = 0
    sys_trans_nodes: int = 0
    env_trans_nodes: int = 0
    manager_nodes: int = 0
    strategy_nodes: int = 0

    def rows(self) -> Iterator[tuple[str, str]]:
        yield "BDD build", f"{self.build_s:.3f} s"
        yield "fixpoint", f"{self.solve_s:.3f} s"
        if self.strategy_s:
            yield "strategy", f"{self.strategy_s:.3f} s"
        yield "iterations", f"{self.rounds} Z / {self.y_steps} Y / {self.x_steps} X"
        yield "cpre calls", str(self.cpre_calls)
        yield "winning set", f"{self.winning_nodes} nodes"
        yield "transitions", f"env {self.env_trans_nodes} / sys {self.sys_trans_nodes} nodes"


@dataclass
class Solution:
    """The outcome of :func:`solve`.

    ``symbolic`` gives the BDDs of the game (for diagnosis and verification); ``winning`` the
    exact winning set (computed on first use after an early exit); ``strategy()`` the explicit
    automaton and ``controller()`` the symbolic one (both raise :class:`Unrealizable` when there
    is none).
    """

    realizable: bool
    backend: str
    semantics: Semantics
    symbolic: SymbolicGame
    region: WinningRegion
    stats: SolveStats = field(default_factory=SolveStats)
    _strategy: SymbolicStrategy | None = None
    _automata: dict[str, Automaton] = field(default_factory=dict)
    _controller: SymbolicAutomaton | None = None

    @property
    def game(self) -> GR1Game:
        return self.symbolic.game

    @property
    def winning(self) -> Node:
        """The exact winning set over the unprimed variables."""
        if not self.region.exact:
            self.region = solve_fixpoint(self.symbolic, semantics=self.semantics, early_exit=False)
        return self.region.z

    def losing_initial(self) -> Node:
        """Initial inputs (standard) or states (robotics) from which the system cannot win."""
        return losing_initial_states(self.symbolic, self.winning, self.semantics)

    def symbolic_strategy(self) -> SymbolicStrategy:
        """The goal-counter strategy as BDD relations (one per goal).

        Raises:
            Unrealizable: if the game is unrealizable.
        """
        if not self.realizable:
            raise Unrealizable(f"{self.game.name or 'the game'} is unrealizable: no strategy")
        if self._strategy is None:
            start = time.perf_counter()
            # as slugs does: no sifting during extraction (measured on AMBA 3: 84 s with it,
            # 43 s without, for the per-goal relations)
            self.symbolic.backend.set_reordering(False)
            self._strategy = build_strategy(self.symbolic, self.region)
            self.stats.strategy_nodes = sum(
                c.when.dag_size + c.target.dag_size for cases in self._strategy.cases for c in cases
            )
            self.stats.strategy_s += time.perf_counter() - start
        return self._strategy

    def strategy(
        self,
        *,
        max_states: int | None = None,
        max_transitions: int | None = None,
        max_seconds: float | None = None,
        prefer: Preference = "progress",
    ) -> Automaton:
        """The explicit strategy automaton (memoised; ``prefer``: see :func:`enumerate_automaton`).

        Raises:
            Unrealizable: if the game is unrealizable.
            OverflowError: if it would have more than ``max_states`` states or
                ``max_transitions`` transitions, or take more than ``max_seconds`` to enumerate.
        """
        if prefer not in self._automata:
            symbolic = self.symbolic_strategy()
            start = time.perf_counter()
            self._automata[prefer] = enumerate_automaton(
                symbolic,
                self.semantics,
                max_states=max_states,
                max_transitions=max_transitions,
                max_seconds=max_seconds,
                prefer=prefer,
            )
            self.stats.strategy_s += time.perf_counter() - start
        return self._automata[prefer]

    def controller(self) -> SymbolicAutomaton:
        """The symbolic strategy the executor can run (memoised; see
        :func:`~fprimepy.synth.controller.build_controller`).

        Raises:
            Unrealizable: if the game is unrealizable.
        """
        if self._controller is None:
            symbolic = self.symbolic_strategy()
            start = time.perf_counter()
            self._controller = build_controller(symbolic, self.semantics)
            self.stats.strategy_s += time.perf_counter() - start
        return self._controller

    def __rich_console__(self, console: Console, options: ConsoleOptions) -> RenderResult:
        verdict = "realizable" if self.realizable else "unrealizable"
        name = self.game.name or "game"
        yield f"{name}: {verdict} ({self.semantics} semantics, dd.{self.backend})"
        table = Table(show_header=False, box=None, pad_edge=False)
        table.add_column(style="bold")
        table.add_column()
        for key, value in self.stats.rows():
            table.add_row(key, value)
        yield table


def solve(
    game: GR1Game,
    *,
    semantics: Semantics = "standard",
    backend: str | None = None,
    reorder: bool = True,
    progress: bool = False,
    recycle: bool = True,
    early_exit: bool = True,
) -> Solution:
    """Decide the realizability of ``game`` (and keep what strategy extraction needs).

    ``semantics``: ``"standard"`` (for every admissible initial input some admissible initial
    output wins: slugs's default) or ``"robotics"`` (every state satisfying both initial conditions
    wins: LTLMoP). ``backend``: ``"cudd"``, ``"autoref"`` or ``None`` (CUDD when importable).
    ``reorder``: CUDD dynamic reordering (sifting) during the fixpoint. ``progress``: show a
    progress line on stderr once the run takes more than a second.

    Raises:
        InputError: if ``semantics`` or ``backend`` is unknown, or the game is ill formed.
    """
    if semantics not in SEMANTICS:
        raise InputError(f"unknown semantics {semantics!r}; choose one of {', '.join(SEMANTICS)}")
    symbolic = build_symbolic(game, backend, reorder=reorder)
    with FixpointProgress(progress) as hook:
        region = solve_fixpoint(
            symbolic, semantics=semantics, early_exit=early_exit, recycle=recycle, progress=hook
        )
    fs = region.stats
    stats = SolveStats(
        build_s=symbolic.build_seconds,
        solve_s=fs.seconds,
        rounds=fs.rounds,
        y_steps=fs.y_steps,
        x_steps=fs.x_steps,
        cpre_calls=fs.cpre_calls,
        early_exit=fs.early_exit,
        winning_nodes=region.z.dag_size,
        sys_trans_nodes=symbolic.sys_trans.dag_size,
        env_trans_nodes=symbolic.env_trans.dag_size,
        manager_nodes=symbolic.backend.node_count(),
    )
    return Solution(
        realizable=region.realizable,
        backend=symbolic.backend.name,
        semantics=semantics,
        symbolic=symbolic,
        region=region,
        stats=stats,
    )
