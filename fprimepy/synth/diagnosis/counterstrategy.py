"""The environment's counterstrategy: how it wins when the system cannot.

The dual of the GR(1) fixpoint (slugs's ``extensionCounterstrategy.hpp``; Könighofer et al. 2013):

    W_env = mu Z . \\/_j nu Y . /\\_i mu X . cox_env( (!J^s_j | Z') & Y' & (J^e_i | X') )

The environment wins from ``Z`` layer ``k+1`` by choosing a system goal ``j`` to block: it stays in
``Y_j`` (where ``J^s_j`` can hold only by dropping to layer ``k``) and reaches each of its own goals
``J^e_i`` in turn, descending the ``X`` layers of goal ``i``. Its memory is the pair ``(i, j)``:
LTLMoP's counterstrategy rank ``(i,j)``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, field

from fprimepy.logic import Automaton, AutState
from fprimepy.logic.automaton import CounterAutState
from fprimepy.synth.backend import Bdd, Node
from fprimepy.synth.diagnosis.operators import env_cox
from fprimepy.synth.fixpoint import Semantics
from fprimepy.synth.symbolic import SymbolicGame

__all__ = ("Counterstrategy", "Memory", "compute_counterstrategy")

Valuation = dict[str, bool]


@dataclass(frozen=True)
class Memory:
    """The counterstrategy's memory: environment goal ``i`` pursued, system goal ``j`` blocked."""

    i: int
    j: int


@dataclass
class _Block:
    """Layer ``k+1`` of ``Z`` for system goal ``j``: ``y = Y_j`` and ``x[i]`` the ``X`` layers."""

    below: Node
    y: Node
    x: list[list[Node]]


@dataclass
class Counterstrategy:
    """The layers of ``W_env`` and the moves they dictate."""

    g: SymbolicGame
    semantics: Semantics
    winning: Node
    layers: list[list[_Block]] = field(default_factory=list)

    # -- where a state is ------------------------------------------------------------------

    def _contains(self, u: Node, state: Valuation) -> bool:
        return bool(self.g.bdd.let(state, u) == self.g.bdd.true)

    def _layer(self, state: Valuation) -> int:
        for k, blocks in enumerate(self.layers):
            if any(self._contains(b.y, state) for b in blocks):
                return k
        raise ValueError("the state is not won by the environment")

    def memory(self, state: Valuation, previous: Memory | None = None) -> Memory:
        """The memory in ``state``: keep the blocked goal while it still works, else pick anew."""
        k = self._layer(state)
        i = previous.i if previous is not None else 0
        if previous is not None and self._contains(self.layers[k][previous.j].y, state):
            return Memory(i, previous.j)
        for j, block in enumerate(self.layers[k]):
            if self._contains(block.y, state):
                return Memory(i, j)
        raise ValueError("the state is not won by the environment")  # pragma: no cover

    def wins(self, state: Valuation) -> bool:
        return self._contains(self.winning, state)

    # -- moves -------------------------------------------------------------------------

    def env_move(self, state: Valuation, mem: Memory) -> Valuation:
        """The environment's next values (over the unprimed names) from ``state``."""
        g, bdd = self.g, self.g.bdd
        k = self._layer(state)
        block = self.layers[k][mem.j]
        xs = block.x[mem.i]
        m = next(r for r, layer in enumerate(xs) if self._contains(layer, state))
        lower = xs[m - 1] if m > 0 else bdd.false
        target = (
            (~g.sys_goals[mem.j] | g.prime(block.below))
            & g.prime(block.y)
            & (g.env_goals[mem.i] | g.prime(lower))
        )
        answers = g.backend.or_forall(~g.sys_trans, target, g.sys_primed)
        moves = bdd.let(state, g.env_trans & answers)
        primed = _first(bdd, moves, g.env_primed)
        unprime = {v: k for k, v in g.primes.items()}
        return {unprime[name]: value for name, value in primed.items()}

    def sys_answers(self, state: Valuation, env_next: Valuation) -> Iterator[Valuation]:
        """Every system answer the system's safety allows (over the unprimed names)."""
        g, bdd = self.g, self.g.bdd
        fixed = state | {g.primes[v]: b for v, b in env_next.items()}
        options = bdd.let(fixed, g.sys_trans)
        unprime = {v: k for k, v in g.primes.items()}
        for a in bdd.pick_iter(options, care_vars=set(g.sys_primed)):
            yield {unprime[name]: a[name] for name in g.sys_primed}

    def advance(self, state: Valuation, nxt: Valuation, mem: Memory) -> Memory:
        """The memory after the transition ``state -> nxt``."""
        g, bdd = self.g, self.g.bdd
        transition = state | {g.primes[v]: b for v, b in nxt.items()}
        i = mem.i
        if bdd.let(transition, g.env_goals[i]) == bdd.true:
            i = (i + 1) % len(g.env_goals)
        return self.memory(nxt, Memory(i, mem.j))

    def goal_holds(self, j: int, state: Valuation, nxt: Valuation) -> bool:
        g, bdd = self.g, self.g.bdd
        transition = state | {g.primes[v]: b for v, b in nxt.items()}
        return bool(bdd.let(transition, g.sys_goals[j]) == bdd.true)

    # -- initial states and the explicit automaton -------------------------------------------

    def initial_states(self) -> list[Valuation]:
        """Initial states the environment wins from.

        ``standard``: the environment picks one initial input that beats every initial choice of
        the system (``\\A y . env_init & sys_init -> W_env``), and every such choice is listed;
        ``robotics``: every losing initial state. Empty when the environment wins only by an
        :meth:`initial_deadlock`.
        """
        g, bdd = self.g, self.g.bdd
        start = g.env_init & g.sys_init
        if self.semantics == "robotics":
            return [dict(a) for a in bdd.pick_iter(start & self.winning, care_vars=set(g.unprimed))]
        admissible = bdd.exist(g.sys_vars, g.env_init)
        startable = bdd.exist(g.sys_vars, start)
        beaten = admissible & startable & bdd.forall(g.sys_vars, start.implies(self.winning))
        if beaten == bdd.false:
            return []
        inputs = _first(bdd, beaten, g.env_vars)
        answers = bdd.pick_iter(bdd.let(inputs, start), care_vars=set(g.sys_vars))
        return [inputs | dict(a) for a in answers]

    def initial_deadlock(self) -> Valuation | None:
        """An admissible initial input for which no initial state satisfies the system's initial
        condition (``standard`` semantics only: with ``robotics`` the initial states are given)."""
        g, bdd = self.g, self.g.bdd
        if self.semantics == "robotics":
            return None
        dead = bdd.exist(g.sys_vars, g.env_init) & ~bdd.exist(g.sys_vars, g.env_init & g.sys_init)
        return None if dead == bdd.false else _first(bdd, dead, g.env_vars)

    def automaton(self, *, max_states: int = 10_000) -> Automaton:
        """The explicit counterstrategy: each state lists every system answer to the environment's
        move (``With no successors`` when there is none: the system is checkmated).

        Raises:
            OverflowError: if it would have more than ``max_states`` states.
        """
        g = self.g
        ids: dict[tuple[tuple[bool, ...], Memory], int] = {}
        info: list[tuple[Valuation, Memory]] = []
        succ: list[list[int]] = []
        queue: deque[int] = deque()

        def state_id(v: Valuation, mem: Memory) -> int:
            key = (tuple(v[n] for n in g.unprimed), mem)
            if key not in ids:
                if len(info) >= max_states:
                    raise OverflowError(f"the counterstrategy has more than {max_states} states")
                ids[key] = len(info)
                info.append((v, mem))
                succ.append([])
                queue.append(ids[key])
            return ids[key]

        initial = [state_id(v, self.memory(v)) for v in self.initial_states()]
        while queue:
            sid = queue.popleft()
            v, mem = info[sid]
            x_next = self.env_move(v, mem)
            for y_next in self.sys_answers(v, x_next):
                nxt = x_next | y_next
                succ[sid].append(state_id(nxt, self.advance(v, nxt, mem)))
        states: dict[int, AutState] = {}
        for sid, (v, mem) in enumerate(info):
            states[sid] = CounterAutState(
                sid,
                {n: v[n] for n in g.env_vars},
                {n: v[n] for n in g.sys_vars},
                mem.j,
                tuple(succ[sid]),
                env_goal=mem.i,
            )
        return Automaton(
            g.env_vars,
            g.sys_vars,
            states,
            tuple(initial),
            g.game.region_encoding,
            {"kind": "counterstrategy", "semantics": self.semantics},
        )


def _first(bdd: Bdd, u: Node, care: tuple[str, ...]) -> Valuation:
    """The least satisfying assignment of ``u`` over ``care`` (binary order, deterministic)."""
    result: Valuation = {}
    for name in care:
        low = bdd.let({name: False}, u)
        if low != bdd.false:
            result[name] = False
            u = low
        else:
            result[name] = True
            u = bdd.let({name: True}, u)
    return result


def _x_layers(g: SymbolicGame, z: Node, y: Node, goal: Node, assumption: Node) -> list[Node]:
    """``mu X . cox_env((!J^s_j | Z') & Y' & (J^e_i | X'))`` with its increasing iterates."""
    bdd = g.bdd
    layers: list[Node] = []
    x = bdd.false
    while True:
        new = env_cox(g, (~goal | g.prime(z)) & g.prime(y) & (assumption | g.prime(x)))
        if new == x:
            return layers
        x = new
        layers.append(x)


def _nu_y(g: SymbolicGame, z: Node, goal: Node) -> tuple[Node, list[list[Node]]]:
    """``nu Y . /\\_i mu X . ...`` for one system goal, with the ``X`` layers of the last round."""
    bdd = g.bdd
    y = bdd.true
    while True:
        xs = [_x_layers(g, z, y, goal, a) for a in g.env_goals]
        new = bdd.true
        for layers in xs:
            new = new & (layers[-1] if layers else bdd.false)
        if new == y:
            return y, xs
        y = new


def compute_counterstrategy(g: SymbolicGame, semantics: Semantics = "standard") -> Counterstrategy:
    """``W_env = mu Z . \\/_j nu Y . /\\_i mu X . cox_env(...)`` with its layers."""
    bdd = g.bdd
    z = bdd.false
    layers: list[list[_Block]] = []
    while True:
        blocks = []
        new = z
        for goal in g.sys_goals:
            y, xs = _nu_y(g, z, goal)
            blocks.append(_Block(z, y, xs))
            new = new | y
        if new == z:
            return Counterstrategy(g, semantics, z, layers)
        layers.append(blocks)
        z = new
