"""The four checks of a symbolic strategy (:class:`~fprimepy.logic.SymbolicAutomaton`), on BDDs.

The game's formulas are translated by this module's own builder into the strategy's manager; of
the strategy only its moves, its initial states and its goal counter are used (the counter is
part of the program being checked: the executor advances it on the strategy's own goals). The
reachable states ``(j, x, y)`` are computed here, from the initial states, along the moves the
environment's safety allows, one BDD per counter value ``j``, and then:

1. Initial states: robotics semantics, every state of ``env_init & sys_init`` is initial;
   standard, every input of ``env_init`` has one; every initial state satisfies both.
2. Moves: ``R_j & env_trans & !\\E y'. D_j`` is empty; every move lands on a numbered state.
3. Safety: ``R_j & env_trans & D_j & !sys_trans`` is empty.
4. Liveness (Emerson and Lei 1986, fair states by nested fixpoints): for each guarantee
   ``J^s_k``, on the transitions that avoid it, ``nu Z. /\\_i mu Y. Z & (EX_{J^e_i} Z | EX Y)``
   within the reachable states is empty: no cycle on which every assumption holds infinitely
   often avoids ``J^s_k``. A state formula is read on the state left, which on a cycle is the
   same as on the state entered.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial

from fprimepy.logic import And, Const, Formula, GR1Game, Iff, Implies, Next, Not, Or, Var
from fprimepy.logic.game import Conjunct
from fprimepy.logic.symbolic_automaton import (
    Bdd,
    Node,
    SymbolicAutomaton,
    first_assignment,
    primed,
)
from fprimepy.logic.types import Semantics
from fprimepy.verify.report import Problem, ProblemKind, VerificationReport, format_valuation

__all__ = ("verify_symbolic",)


def _build(bdd: Bdd, formula: Formula) -> Node:
    """The BDD of ``formula`` (``next(v)`` is ``v'``), iteratively: any depth."""
    done: dict[tuple[int, bool], Node] = {}
    stack: list[tuple[Formula, bool, bool]] = [(formula, False, False)]
    while stack:
        f, nxt, expanded = stack.pop()
        key = (id(f), nxt)
        if key in done:
            continue
        match f:
            case Const(value):
                done[key] = bdd.true if value else bdd.false
                continue
            case Var(name):
                done[key] = bdd.var(primed(name) if nxt else name)
                continue
        children: tuple[tuple[Formula, bool], ...]
        match f:
            case Next(arg):
                children = ((arg, True),)
            case Not(arg):
                children = ((arg, nxt),)
            case And(args) | Or(args):
                children = tuple((a, nxt) for a in args)
            case Implies(lhs, rhs) | Iff(lhs, rhs):
                children = ((lhs, nxt), (rhs, nxt))
            case _:  # pragma: no cover - exhaustive
                raise TypeError(f"not a formula: {f!r}")
        if not expanded:
            stack.append((f, nxt, True))
            stack.extend((c, n, False) for c, n in children if (id(c), n) not in done)
            continue
        parts = [done[(id(c), n)] for c, n in children]
        match f:
            case Next(_) | Not(_):
                done[key] = parts[0] if isinstance(f, Next) else ~parts[0]
            case And(_):
                result = bdd.true
                for p in parts:
                    result = result & p
                done[key] = result
            case Or(_):
                result = bdd.false
                for p in parts:
                    result = result | p
                done[key] = result
            case Implies(_, _):
                done[key] = ~parts[0] | parts[1]
            case Iff(_, _):
                done[key] = parts[0].equiv(parts[1])
    return done[(id(formula), False)]


def _and_exists(bdd: Bdd, u: Node, v: Node, names: Sequence[str]) -> Node:
    """``\\E names. u & v`` (CUDD's relational product when the manager is CUDD's)."""
    if type(bdd).__module__ == "dd.cudd":
        from dd import cudd

        return cudd.and_exists(u, v, names)
    return bdd.exist(names, u & v)


class _Loop:
    """The closed loop of strategy and environment: the counter ``j`` in variables of its own
    (``@goal0`` .., and primed), one relation ``T(j, x, y, j', x', y')``."""

    def __init__(self, a: SymbolicAutomaton, env_trans: Node) -> None:
        self.a, self.bdd = a, a.bdd
        bdd = a.bdd
        self.n = n = len(a.moves)
        self.bits = tuple(f"@goal{b}" for b in range(max(1, (n - 1).bit_length())))
        for bit in self.bits:
            if bit not in bdd.vars:
                bdd.declare(bit, primed(bit))
        # the counter on top: every move reads it (at the bottom, GenBuf 10's relation explodes)
        order = sorted(bdd.vars, key=bdd.level_of_var)
        top = [n for b in self.bits for n in (b, primed(b))]
        bdd.reorder({name: k for k, name in enumerate([*top, *(n for n in order if n not in top)])})
        self.current = (*a.names, *self.bits)
        self.following = tuple(primed(v) for v in self.current)
        self.to_current = dict(zip(self.following, self.current, strict=True))
        self.to_next = dict(zip(self.current, self.following, strict=True))
        relation = bdd.false
        for j in range(n):
            row, prefix, r = [bdd.false] * n, bdd.true, j
            for _ in range(n):  # the counter moves past every goal the move satisfies
                row[r] = row[r] | (prefix & ~a.goals[r])
                prefix = prefix & a.goals[r]
                r = (r + 1) % n
                if prefix == bdd.false:
                    break
            else:
                row[j] = row[j] | prefix
            moves = env_trans & a.moves[j] & self.counter(j)
            for r, part in enumerate(row):
                if part != bdd.false:
                    relation = relation | (moves & part & self.counter(r, nxt=True))
        self.relation = relation

    def counter(self, j: int, *, nxt: bool = False) -> Node:
        width = len(self.bits)
        return self.bdd.cube(
            {
                primed(b) if nxt else b: bool((j >> (width - 1 - k)) & 1)
                for k, b in enumerate(self.bits)
            }
        )

    def image(self, states: Node) -> Node:
        u = _and_exists(self.bdd, states, self.relation, self.current)
        return self.bdd.let(self.to_current, u)

    def pre(self, states: Node, edge: Node, relation: Node | None = None) -> Node:
        """The states with a move within ``edge`` (and ``relation``, default all) into
        ``states``."""
        target = self.bdd.let(self.to_next, states) & edge
        moves = self.relation if relation is None else relation
        return _and_exists(self.bdd, moves, target, self.following)

    def at(self, states: Node, j: int) -> Node:
        """The valuations (over ``x, y``) of ``states`` with counter ``j``."""
        return self.bdd.exist(self.bits, states & self.counter(j))


def _fair(
    loop: _Loop,
    within: Node,
    avoid: Node,
    env_goals: Sequence[Node],
    relation: Node | None = None,
) -> Node:
    """``nu Z. /\\_i mu Y. Z & (EX_{avoid & J_i} Z | EX_avoid Y)`` (Emerson and Lei 1986)."""
    bdd = loop.bdd
    z = within
    while True:
        new = z
        for goal in env_goals:
            y = frontier = z & loop.pre(z, avoid & goal, relation)
            while frontier != bdd.false:
                frontier = z & loop.pre(frontier, avoid, relation) & ~y
                y = y | frontier
            new = new & y
        if new == z:
            return z
        z = new


def _example(bdd: Bdd, u: Node, names: Sequence[str]) -> dict[str, bool]:
    """The first valuation of ``names`` in ``u`` (which is not empty)."""
    found = first_assignment(bdd, u, names)
    assert found is not None
    return found


def _violating(
    reach: Sequence[Node], env_trans: Node, moves: Sequence[Node], conjunct: Node, j: int
) -> Node:
    """The moves from the states of counter ``j`` that break ``conjunct``."""
    return reach[j] & env_trans & moves[j] & ~conjunct


def _same_goal(bdd: Bdd, ours: Node, theirs: Node, names: Sequence[str]) -> bool:
    """Whether the strategy's goal ``theirs`` is ours, read on the state left or entered."""
    if ours == theirs:
        return True
    if not bdd.support(ours) <= set(names):
        return False
    return bool(bdd.let({v: primed(v) for v in names}, ours) == theirs)


def verify_symbolic(
    game: GR1Game, a: SymbolicAutomaton, *, semantics: Semantics = "standard"
) -> VerificationReport:
    """Check ``a`` against ``game`` (see the module); the report names at most one problem of
    each kind, with an example valuation."""
    bdd = a.bdd
    problems: list[Problem] = []
    if set(game.env_vars) != set(a.env_vars) or set(game.sys_vars) != set(a.sys_vars):
        message = (
            f"the strategy's inputs {', '.join(a.env_vars)} and outputs {', '.join(a.sys_vars)} "
            f"are not the game's {', '.join(game.env_vars)} and {', '.join(game.sys_vars)}"
        )
        return VerificationReport((Problem("variables", message),), semantics=semantics)

    def part(conjuncts: Sequence[Conjunct]) -> Node:
        result = bdd.true
        for c in conjuncts:
            result = result & _build(bdd, c.formula)
        return result

    env_init, sys_init = part(game.env_init), part(game.sys_init)
    env_trans = part(game.env_safety)
    names = a.names
    both = env_init & sys_init
    if semantics == "robotics":
        missing = both & ~a.init
        what = "no initial state for"
    else:
        missing = env_init & ~bdd.exist(a.sys_vars, a.init & sys_init)
        what = "no initial state for the input"
    if missing != bdd.false:
        shown = _example(bdd, missing, names if semantics == "robotics" else a.env_vars)
        problems.append(
            Problem("missing_initial_state", f"{what} {format_valuation(shown)}", valuation=shown)
        )
    bad_init = a.init & ~both
    if bad_init != bdd.false:
        shown = _example(bdd, bad_init, names)
        problems.append(
            Problem(
                "initial_state_violates_init",
                f"the initial state {format_valuation(shown)} violates the initial conditions",
                valuation=shown,
            )
        )
    loop = _Loop(a, env_trans)
    reached = frontier = a.init & loop.counter(0)
    while frontier != bdd.false:
        frontier = loop.image(frontier) & ~reached
        reached = reached | frontier
    reach = [loop.at(reached, j) for j in range(loop.n)]
    next_names = (*names, *(primed(v) for v in names))

    def first_problem(
        kind: ProblemKind,
        bad: Callable[[int], Node],
        text: Callable[[dict[str, bool], int], str],
        care: Sequence[str],
        origin: Conjunct | None = None,
    ) -> None:
        for j in range(loop.n):
            u = bad(j)
            if u != bdd.false:
                shown = _example(bdd, u, care)
                problems.append(
                    Problem(
                        kind,
                        text(shown, j),
                        origin=origin.origin if origin is not None else None,
                        valuation=shown,
                    )
                )
                return

    env_next = tuple(primed(v) for v in a.env_vars)
    first_problem(
        "missing_successor",
        lambda j: reach[j] & env_trans & ~bdd.exist(a.sys_next, a.moves[j]),
        lambda s, j: (
            f"goal counter {j}, state {format_valuation({v: s[v] for v in names})}: "
            f"no move for the input {format_valuation({v: s[primed(v)] for v in a.env_vars})}"
        ),
        (*names, *env_next),
    )
    first_problem(
        "dangling_successor",
        lambda j: reach[j] & ~a.reach[j],
        lambda s, j: (
            f"a move reaches goal counter {j}, state {format_valuation(s)}, which the "
            "strategy does not number"
        ),
        names,
    )
    for c in game.sys_safety:
        conjunct = _build(bdd, c.formula)
        before = len(problems)
        first_problem(
            "sys_safety_violation",
            partial(_violating, reach, env_trans, a.moves, conjunct),
            lambda s, j: (
                f"goal counter {j}: the move {format_valuation(s)} violates the system's safety"
            ),
            next_names,
            c,
        )
        if len(problems) > before:
            break
    env_goals = [_build(bdd, c.formula) for c in game.env_liveness] or [bdd.true]
    sys_goals = [_build(bdd, c.formula) for c in game.sys_liveness]
    by_counter = len(a.goals) == len(sys_goals) and all(
        _same_goal(bdd, ours, theirs, names)
        for ours, theirs in zip(sys_goals, a.goals, strict=True)
    )
    for k, c in enumerate(game.sys_liveness):
        if by_counter:  # on the cycles that keep counter k and never satisfy its goal
            stay = loop.counter(k) & loop.counter(k, nxt=True) & ~a.goals[k]
            fair = _fair(loop, reached & loop.counter(k), bdd.true, env_goals, loop.relation & stay)
        else:  # on every cycle that avoids the goal
            fair = _fair(loop, reached, ~sys_goals[k], env_goals)
        before = len(problems)
        first_problem(
            "goal_avoiding_cycle",
            partial(loop.at, fair),
            lambda s, j: (
                f"from goal counter {j}, state {format_valuation(s)}, the environment "
                "can keep its goals while this goal is never reached"
            ),
            names,
            c,
        )
        if len(problems) > before:
            break
    return VerificationReport(
        tuple(problems),
        semantics=semantics,
        states=len(a),
        reachable=int(bdd.count(reached, nvars=len(loop.current))),
        transitions=int(bdd.count(reached & loop.relation, nvars=2 * len(loop.current))),
    )
