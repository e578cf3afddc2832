"""The four checks of a strategy automaton against a GR(1) game, on explicit states.

1. Initial states: every admissible initial valuation has an initial state.
2. Moves: from every reachable state, every environment move allowed by the environment's safety has
   a successor whose inputs are that move.
3. Safety: every transition the environment's safety allows satisfies the system's safety.
4. Liveness: no cycle on which every environment goal holds infinitely often avoids a system goal.

Only states reachable from the initial states along transitions allowed by the environment's safety
are checked: once the environment breaks an assumption, the system owes nothing. Nondeterminism (two
successors for one environment move) is treated as the environment's choice, which is sound: a
verified automaton is correct whichever successor an executor picks.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property, partial

import numpy as np

from fprimepy.errors import InputError
from fprimepy.logic.automaton import Automaton
from fprimepy.logic.formula import Formula
from fprimepy.logic.game import Conjunct, GR1Game
from fprimepy.logic.types import Semantics, StateId, VarName
from fprimepy.verify.coverage import Missing, admitted, missing_among, missing_valuations
from fprimepy.verify.evaluator import (
    Evaluator,
    compile_conjunction,
    compile_formula,
    mentioned,
)
from fprimepy.verify.graphs import Mask, Transitions
from fprimepy.verify.report import Problem, VerificationReport, format_valuation

__all__ = ("DEFAULT_LIMIT", "Semantics", "verify")

DEFAULT_LIMIT = 2**20
"""The most valuations any one enumeration may visit (initial valuations, moves of all states)."""
_MAX_PER_KIND = 50

State = Mapping[VarName, bool]


@dataclass(frozen=True)
class _Part:
    """A game part compiled for evaluation (each evaluator compiled on first use)."""

    conjuncts: tuple[Conjunct, ...]
    supports: tuple[tuple[frozenset[VarName], frozenset[VarName]], ...]
    current: frozenset[VarName]
    nxt: frozenset[VarName]

    @staticmethod
    def of(conjuncts: tuple[Conjunct, ...]) -> _Part:
        supports = []
        for c in conjuncts:
            a, b = mentioned(c.formula)
            supports.append((frozenset(a), frozenset(b)))
        cur = frozenset().union(*(a for a, _ in supports))
        nxt = frozenset().union(*(b for _, b in supports))
        return _Part(conjuncts, tuple(supports), cur, nxt)

    @cached_property
    def whole(self) -> Evaluator:
        return compile_conjunction([c.formula for c in self.conjuncts])

    @cached_property
    def evaluators(self) -> tuple[Evaluator, ...]:
        return tuple(compile_formula(c.formula) for c in self.conjuncts)

    @cached_property
    def groups(self) -> tuple[tuple[tuple[VarName, ...], tuple[VarName, ...], Evaluator], ...]:
        """The conjuncts grouped by the variables they read, each group compiled as one
        conjunction: ``(current, next, evaluator)`` (a grid's 400 moves read the same bits)."""
        by_support: dict[tuple[tuple[VarName, ...], tuple[VarName, ...]], list[Formula]] = {}
        for c, (a, b) in zip(self.conjuncts, self.supports, strict=True):
            by_support.setdefault((tuple(sorted(a)), tuple(sorted(b))), []).append(c.formula)
        return tuple((a, b, compile_conjunction(fs)) for (a, b), fs in by_support.items())

    def holds(self, cur: State, nxt: State) -> bool:
        return self.whole(cur, nxt)

    def violated(self, cur: State, nxt: State) -> list[Conjunct]:
        if self.whole(cur, nxt):
            return []
        pairs = zip(self.conjuncts, self.evaluators, strict=True)
        return [c for c, ev in pairs if not ev(cur, nxt)]

    def satisfying(self, graph: Transitions) -> Mask:
        """Which of ``graph``'s transitions satisfy the whole part, a group at a time."""
        ok = np.ones(len(graph.src), dtype=np.bool_)
        for cur, nxt, evaluator in self.groups:
            ok &= graph.satisfying(evaluator, cur, nxt)
        return ok


class _Checker:
    def __init__(self, game: GR1Game, aut: Automaton, semantics: Semantics, limit: int) -> None:
        self.game, self.aut, self.semantics, self.limit = game, aut, semantics, limit
        self.problems: list[Problem] = []
        self.unchecked: list[str] = []
        self.counts: dict[str, int] = {}
        self.env_init = _Part.of(game.env_init)
        self.sys_init = _Part.of(game.sys_init)
        self.env_safety = _Part.of(game.env_safety)
        self.sys_safety = _Part.of(game.sys_safety)
        self.env_goals = [_Part.of((c,)) for c in game.env_liveness]
        self.sys_goals = [_Part.of((c,)) for c in game.sys_liveness]
        self.values: dict[StateId, dict[VarName, bool]] = {}
        self.parent: dict[StateId, StateId | None] = {}

    # -- bookkeeping --------------------------------------------------------------------------

    def trace_to(self, state: StateId) -> tuple[StateId, ...]:
        """The breadth-first path from an initial state to ``state`` (empty if not reached)."""
        if state not in self.parent:
            return ()
        path = [state]
        step = self.parent[state]
        while step is not None:
            path.append(step)
            step = self.parent[step]
        return tuple(reversed(path))

    def report(self, problem: Problem) -> None:
        if problem.states and not problem.trace and problem.kind != "variables":
            problem = replace(problem, trace=self.trace_to(problem.states[0]))
        n = self.counts.get(problem.kind, 0) + 1
        self.counts[problem.kind] = n
        if n <= _MAX_PER_KIND:
            self.problems.append(problem)
        elif n == _MAX_PER_KIND + 1:
            self.unchecked.append(
                f"only the first {_MAX_PER_KIND} problems of kind {problem.kind!r} are listed"
            )

    # -- 0. the automaton speaks about the game's variables ---------------------------------------

    def check_variables(self) -> bool:
        aut, game = self.aut, self.game
        ok = True
        for names, own, other, side in (
            (game.env_vars, aut.env_vars, aut.sys_vars, "input"),
            (game.sys_vars, aut.sys_vars, aut.env_vars, "output"),
        ):
            for v in names:
                if v in own:
                    continue
                ok = False
                where = "an output" if v in other else "absent"
                self.report(
                    Problem("variables", f"the game's {side} {v!r} is {where} in the automaton")
                )
        if not ok:
            return False
        for sid, st in aut.states.items():
            gaps = [v for v in game.env_vars if v not in st.inputs]
            gaps += [v for v in game.sys_vars if v not in st.outputs]
            if gaps:
                ok = False
                self.report(
                    Problem("variables", f"state {sid} gives no value to {gaps}", states=(sid,))
                )
                continue
            self.values[sid] = {**st.inputs, **st.outputs}
            for t in st.successors:
                if t not in aut.states:
                    ok = False
                    self.report(
                        Problem(
                            "dangling_successor",
                            f"state {sid} lists successor {t}, which is not a state",
                            states=(sid,),
                        )
                    )
        for sid in aut.initial:
            if sid not in aut.states:
                ok = False
                self.report(
                    Problem("dangling_successor", f"initial state {sid} is not a state", (sid,))
                )
        return ok

    # -- 1. initial states ---------------------------------------------------------------------

    def initial_states(self) -> list[StateId]:
        """The automaton's initial states that satisfy both initial conditions."""
        by_valuation = self.aut.meta.get("initial") == "by-valuation"
        good: list[StateId] = []
        for sid in self.aut.initial:
            v = self.values[sid]
            if not self.env_init.holds(v, v):
                continue
            bad = self.sys_init.violated(v, v)
            if not bad:
                good.append(sid)
            elif not by_valuation:
                for c in bad:
                    self.report(
                        Problem(
                            "initial_state_violates_init",
                            f"initial state {sid} violates the system's initial condition",
                            states=(sid,),
                            origin=c.origin,
                        )
                    )
        return good

    def check_initial_coverage(self, initial: Sequence[StateId]) -> None:
        game = self.game
        values = [self.values[s] for s in initial]
        if self.semantics == "standard":
            read = [v for v in game.env_vars if v in self.env_init.current]
            quantified = [v for v in game.sys_vars if v in self.env_init.current]
            free = [v for v in game.env_vars if v not in self.env_init.current]
            part = self.env_init
            what = "the environment's initial values"
            need = "has no initial state satisfying the system's initial condition"
        else:
            reads = self.env_init.current | self.sys_init.current
            every = (*game.env_vars, *game.sys_vars)
            read = [v for v in every if v in reads]
            quantified = []
            free = [v for v in every if v not in reads]
            part = _Part.of(game.env_init + game.sys_init)
            what = "the initial valuation"
            need = "satisfies both initial conditions but is not an initial state"
        result = missing_valuations(
            lambda a: part.holds(a, a), read, quantified, free, values, limit=self.limit
        )
        if not isinstance(result, Missing):
            self.unchecked.append(
                f"initial coverage: the initial conditions read {result.bits} variables, "
                f"2^{result.bits} valuations exceed the limit of {self.limit}; only checked that "
                "each initial state satisfies them"
            )
            return
        for example in result.examples:
            self.report(
                Problem(
                    "missing_initial_state",
                    f"{what} {format_valuation(example)} {need}"
                    + (f" ({result.count} such valuations)" if result.count > 1 else ""),
                    valuation=example,
                )
            )

    # -- 2 and 3. moves and safety --------------------------------------------------------------

    def explore(self, initial: Sequence[StateId]) -> tuple[list[StateId], list[tuple[int, int]]]:
        """Reachable states and the transitions the environment's safety allows; safety checked.

        The safety parts are evaluated on arrays (:class:`~fprimepy.verify.graphs.Transitions`):
        first over every transition of the states reachable along any successor, then the
        breadth-first search keeps those the environment's safety allows (with parents, for the
        traces), and the system's safety is reported on those, transition by transition.
        """
        states = self.aut.states
        seen = set(initial)
        candidates_order = list(dict.fromkeys(initial))
        k = 0
        while k < len(candidates_order):
            for t in states[candidates_order[k]].successors:
                if t not in seen:
                    seen.add(t)
                    candidates_order.append(t)
            k += 1
        candidates = [(s, t) for s in candidates_order for t in states[s].successors]
        names = (*self.game.env_vars, *self.game.sys_vars)
        graph = Transitions.of(candidates_order, candidates, self.values, names)
        allowed = self.env_safety.satisfying(graph).tolist()
        safe = self.sys_safety.satisfying(graph).tolist()
        first = {}
        position = 0
        for s in candidates_order:
            first[s] = position
            position += len(states[s].successors)
        self.parent = dict.fromkeys(initial)
        reached = set(initial)
        order: list[StateId] = []
        edges: list[tuple[int, int]] = []
        queue = deque(dict.fromkeys(initial))
        while queue:
            s = queue.popleft()
            order.append(s)
            for offset, t in enumerate(states[s].successors):
                index = first[s] + offset
                if not allowed[index]:
                    continue
                edges.append((s, t))
                if not safe[index]:
                    for c in self.sys_safety.violated(self.values[s], self.values[t]):
                        self.report(
                            Problem(
                                "sys_safety_violation",
                                f"transition {s} -> {t} violates the system's safety",
                                states=(s, t),
                                origin=c.origin,
                            )
                        )
                if t not in reached:
                    reached.add(t)
                    self.parent[t] = s
                    queue.append(t)
        return order, edges

    def check_moves(self, reachable: Sequence[StateId], edges: Sequence[tuple[int, int]]) -> None:
        game = self.game
        read = [v for v in game.env_vars if v in self.env_safety.nxt]
        quantified = [v for v in game.sys_vars if v in self.env_safety.nxt]
        free = [v for v in game.env_vars if v not in self.env_safety.nxt]
        bits = len(read) + len(quantified)
        # The allowed moves depend only on the current values env_safety reads: enumerate them
        # once per distinct such valuation.
        reads_now = sorted(self.env_safety.current)
        keys = {s: tuple(self.values[s][v] for v in reads_now) for s in reachable}
        distinct = len(set(keys.values()))
        if distinct * 2**bits > self.limit:
            self.unchecked.append(
                f"environment moves: the environment's safety reads {bits} next-state variables; "
                f"{distinct} distinct current valuations x 2^{bits} moves exceed the limit of "
                f"{self.limit}"
            )
            return
        successors: dict[StateId, list[State]] = {s: [] for s in reachable}
        for s, t in edges:
            successors[s].append(self.values[t])
        cache: dict[tuple[bool, ...], list[dict[VarName, bool]]] = {}
        for s in reachable:
            cur = self.values[s]
            wanted = cache.get(keys[s])
            if wanted is None:
                wanted = admitted(partial(self.env_safety.holds, cur), read, quantified)
                cache[keys[s]] = wanted
            result = missing_among(wanted, read, free, successors[s], examples=1)
            for example in result.examples:
                more = f" ({result.count} moves lack one)" if result.count > 1 else ""
                self.report(
                    Problem(
                        "missing_successor",
                        f"state {s} has no successor for the environment move "
                        f"{format_valuation(example)}{more}",
                        states=(s,),
                        valuation=example,
                    )
                )

    # -- 4. liveness -------------------------------------------------------------------------

    def check_liveness(
        self, reachable: Sequence[StateId], edges: Sequence[tuple[int, int]]
    ) -> None:
        """Per system goal: the components of the transitions avoiding it that hold a cycle on
        which every environment goal holds (there the environment keeps its promises and the
        system never reaches the goal)."""
        names = (*self.game.env_vars, *self.game.sys_vars)
        graph = Transitions.of(reachable, edges, self.values, names)

        def satisfying(part: _Part) -> Mask:
            return graph.satisfying(part.holds, sorted(part.current), sorted(part.nxt))

        env_marks = [satisfying(g) for g in self.env_goals]
        for j, goal in enumerate(self.sys_goals):
            for component in graph.fair_components(~satisfying(goal), env_marks):
                self.report_cycle(j, goal, component)

    def report_cycle(self, j: int, goal: _Part, states: tuple[StateId, ...]) -> None:
        shown = ", ".join(str(s) for s in states[:12]) + (", ..." if len(states) > 12 else "")
        fair = " while every environment goal holds on it" if self.env_goals else ""
        self.report(
            Problem(
                "goal_avoiding_cycle",
                f"system goal {j} never holds on the cycle through states {shown}{fair}",
                states=states,
                origin=goal.conjuncts[0].origin,
            )
        )


def verify(
    game: GR1Game,
    aut: Automaton,
    *,
    semantics: Semantics = "standard",
    limit: int = DEFAULT_LIMIT,
) -> VerificationReport:
    """Model-check the explicit strategy ``aut`` against ``game``.

    ``semantics="standard"``: for every environment valuation satisfying the environment's initial
    condition there must be an initial state (with those inputs) satisfying the system's.
    ``"robotics"`` (slugs' ``--sysInitRoboticsSemantics``, LTLMoP's choice): every full valuation
    satisfying both initial conditions must be an initial state. Enumerations that would visit more
    than ``limit`` valuations are skipped and listed in :attr:`VerificationReport.unchecked`.

    Raises:
        InputError: if ``semantics`` is unknown.
    """
    if semantics not in ("standard", "robotics"):
        raise InputError(f"unknown semantics {semantics!r}; choose standard or robotics")
    checker = _Checker(game, aut, semantics, limit)
    n_transitions = sum(len(s.successors) for s in aut.states.values())
    if not checker.check_variables():
        return VerificationReport(
            tuple(checker.problems), tuple(checker.unchecked), semantics, len(aut), 0, n_transitions
        )
    initial = checker.initial_states()
    checker.check_initial_coverage(initial)
    reachable, edges = checker.explore(initial)
    checker.check_moves(reachable, edges)
    checker.check_liveness(reachable, edges)
    return VerificationReport(
        tuple(checker.problems),
        tuple(checker.unchecked),
        semantics,
        len(aut),
        len(reachable),
        n_transitions,
    )
