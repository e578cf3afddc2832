"""A GR(1) game as BDDs: :class:`SymbolicGame`, built from a :class:`~fprimepy.logic.GR1Game`.

Variable order: environment variables first, then system variables (slugs's order), each variable
followed by its primed copy ``name'`` (the next value), so that priming is a swap of neighbours.
With CUDD each pair is grouped, so dynamic reordering (sifting) moves the pair as one block.

Liveness conjuncts are kept as *transition* formulas over current and next values (slugs's
transition-based GR(1)): a conjunct without ``next`` is read in the next state (``J'``), which is
the state-based reading of Bloem et al. 2012 with the goal evaluated where ``cpre`` lands.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from fprimepy.errors import InputError
from fprimepy.logic import (
    And,
    Const,
    Formula,
    GR1Game,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Var,
)
from fprimepy.logic.formula import variables
from fprimepy.synth.backend import Backend, Bdd, Node, open_backend

__all__ = ("FormulaBuilder", "SymbolicGame", "build_symbolic", "conjoin", "prime_name")


def prime_name(name: str) -> str:
    """The BDD variable that holds the next value of ``name``."""
    return f"{name}'"


class FormulaBuilder:
    """Formula trees to BDDs, memoised on the tree nodes (so shared subformulas are built once)."""

    def __init__(self, backend: Backend) -> None:
        self.backend = backend
        self.bdd = backend.bdd
        # keyed by id(); the formulas are kept alive by ``self.keep``
        self.memo: dict[tuple[int, bool], Node] = {}
        self.keep: list[Formula] = []

    def build(self, f: Formula, primed: bool = False) -> Node:
        key = (id(f), primed)
        cached = self.memo.get(key)
        if cached is not None:
            return cached
        result = self._build(f, primed)
        self.memo[key] = result
        self.keep.append(f)
        return result

    def _build(self, f: Formula, primed: bool) -> Node:
        bdd = self.bdd
        match f:
            case Const(value):
                return bdd.true if value else bdd.false
            case Var(name):
                return bdd.var(prime_name(name) if primed else name)
            case Next(arg):
                if primed:
                    raise InputError(f"next(next(...)) is not GR(1): {f}")
                return self.build(arg, True)
            case Not(arg):
                return ~self.build(arg, primed)
            case And(args):
                return conjoin([self.build(a, primed) for a in args], bdd.true)
            case Or(args):
                return ~conjoin([~self.build(a, primed) for a in args], bdd.true)
            case Implies(lhs, rhs):
                return self.build(lhs, primed).implies(self.build(rhs, primed))
            case Iff(lhs, rhs):
                return self.build(lhs, primed).equiv(self.build(rhs, primed))
        raise TypeError(f"not a formula: {f!r}")  # pragma: no cover - exhaustive match


def conjoin(nodes: Sequence[Node], true: Node) -> Node:
    """The conjunction of ``nodes``, as a balanced tree (smaller intermediate BDDs than a chain)."""
    items = [n for n in nodes if n != true]
    if not items:
        return true
    while len(items) > 1:
        paired = [items[k] & items[k + 1] for k in range(0, len(items) - 1, 2)]
        if len(items) % 2:
            paired.append(items[-1])
        items = paired
    return items[0]


@dataclass
class SymbolicGame:
    """The six parts of a GR(1) game as BDDs in one manager.

    ``env_trans`` ranges over ``x, y, x'``; ``sys_trans`` over ``x, y, x', y'``. ``env_goals``
    (assumptions ``J^e_i``) and ``sys_goals`` (guarantees ``J^s_j``) are transition formulas. A
    conjunct written over current values only (a state formula ``J``: "infinitely often J") holds
    on a transition either from a ``J`` state or into one; both readings define the same winning
    region, but not the same strategy. A conjunct over its own player's variables only (a region
    the system is to visit, a door the environment is to open) is read on the state entered: that
    player's own move reaches it, and the goal counter moves on at once. A conjunct that reads the
    other player's variables is read on the state left, as slugs reads them all: its owner cannot
    choose the other's next values, and moving into ``J`` would split every layer by them.
    Measured (explicit states, slugs's in brackets): grid 16x16 1,541 (3,173), GenBuf 5 6,855
    (7,553); with every state guarantee read on the state entered GenBuf 5 had more than 11,000.
    On a 30 x 30 grid mission an assumption over a sensor read on the state left cost 50 % more
    ``X`` iterations (39,977 against 26,471).

    ``sys_trans_parts`` keeps the conjuncts of ``sys_trans`` (for partitioned image computations).
    """

    backend: Backend
    game: GR1Game
    env_vars: tuple[str, ...]
    sys_vars: tuple[str, ...]
    env_init: Node
    sys_init: Node
    env_trans: Node
    sys_trans: Node
    env_goals: tuple[Node, ...]
    sys_goals: tuple[Node, ...]
    sys_trans_parts: tuple[Node, ...] = ()
    build_seconds: float = 0.0
    primes: dict[str, str] = field(default_factory=dict)

    @property
    def bdd(self) -> Bdd:
        return self.backend.bdd

    def __post_init__(self) -> None:
        # the quantified variable lists are read on every cpre: computed once
        self.env_primed: tuple[str, ...] = tuple(prime_name(v) for v in self.env_vars)
        self.sys_primed: tuple[str, ...] = tuple(prime_name(v) for v in self.sys_vars)
        self.unprimed: tuple[str, ...] = (*self.env_vars, *self.sys_vars)
        self.primed: tuple[str, ...] = (*self.env_primed, *self.sys_primed)

    def prime(self, u: Node) -> Node:
        """``u`` over ``x, y`` moved to ``x', y'`` (``u`` must not mention primed variables)."""
        return self.backend.swap(u, self.primes)

    def unprime(self, u: Node) -> Node:
        """``u`` over ``x', y'`` moved to ``x, y``."""
        return self.backend.swap(u, self.primes)

    def formula(self, f: Formula, primed: bool = False) -> Node:
        """The BDD of a formula over this game's variables."""
        return FormulaBuilder(self.backend).build(f, primed)


def _ordered_conjunction(nodes: Iterable[Node], bdd: Bdd) -> Node:
    """Conjoin transition conjuncts smallest-support-first, as a balanced tree.

    Measured on AMBA 3's 82 system conjuncts: 9,044 nodes against 11,710 for the conjunction in
    file order, and a 1.5x faster fixpoint (a partitioned relation with early quantification was
    1.5-1.9x slower than this monolithic one, so the solver uses the monolithic relation).
    """
    items = sorted(nodes, key=lambda u: (len(bdd.support(u)), u.dag_size))
    return conjoin(items, bdd.true)


def build_symbolic(
    game: GR1Game,
    backend: Backend | str | None = None,
    *,
    reorder: bool = True,
    group_primes: bool = True,
) -> SymbolicGame:
    """The BDDs of ``game`` in a fresh manager of ``backend`` (or the given open manager).

    ``group_primes``: with CUDD, keep each variable next to its primed copy during reordering.

    Raises:
        InputError: if the game is not well formed (e.g. nested ``next``).
    """
    start = time.perf_counter()
    be = backend if isinstance(backend, Backend) else open_backend(backend, reorder=reorder)
    bdd = be.bdd
    primes: dict[str, str] = {}
    for name in (*game.env_vars, *game.sys_vars):
        bdd.declare(name, prime_name(name))
        primes[name] = prime_name(name)
    if be.name == "cudd" and group_primes:
        for name in primes:
            bdd.group({name: 2})
    builder = FormulaBuilder(be)

    def part(name: str) -> list[Node]:
        return [builder.build(c.formula) for c in getattr(game, name)]

    env_names = frozenset(game.env_vars)

    def goal(f: Formula, *, guarantee: bool) -> Node:
        """A liveness conjunct as a transition formula (see :class:`SymbolicGame`)."""
        found = variables(f)
        if any(primed for _, primed in found):
            return builder.build(f)
        own = {name in env_names for name, _ in found} <= {not guarantee}
        return builder.build(f, primed=own)

    env_trans_parts = part("env_safety")
    sys_trans_parts = part("sys_safety")
    symbolic = SymbolicGame(
        backend=be,
        game=game,
        env_vars=tuple(game.env_vars),
        sys_vars=tuple(game.sys_vars),
        env_init=conjoin(part("env_init"), bdd.true),
        sys_init=conjoin(part("sys_init"), bdd.true),
        env_trans=_ordered_conjunction(env_trans_parts, bdd),
        sys_trans=_ordered_conjunction(sys_trans_parts, bdd),
        env_goals=tuple(goal(c.formula, guarantee=False) for c in game.env_liveness) or (bdd.true,),
        sys_goals=tuple(goal(c.formula, guarantee=True) for c in game.sys_liveness) or (bdd.true,),
        sys_trans_parts=tuple(sys_trans_parts),
        primes=primes,
    )
    symbolic.build_seconds = time.perf_counter() - start
    return symbolic
