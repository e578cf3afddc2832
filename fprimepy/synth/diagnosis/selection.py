"""A game's conjuncts as BDDs, built once, and symbolic games over any subset of them.

The deletion-based core search asks the same question of many sub-specifications; building every
conjunct's BDD once in one manager and conjoining subsets makes each question a few BDD operations
instead of a fresh compilation.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

from fprimepy.logic import Conjunct, GR1Game
from fprimepy.logic.formula import variables
from fprimepy.logic.game import PARTS, Part
from fprimepy.synth.backend import Node
from fprimepy.synth.symbolic import SymbolicGame, build_symbolic, conjoin

__all__ = ("FIXED_KINDS", "Item", "Selection")

FIXED_KINDS = frozenset({"topology", "region", "memory"})
"""Origins of generated constraints: always kept, never blamed on the user."""


@dataclass(frozen=True)
class Item:
    """One conjunct of the game: its part, its index in that part, its BDD."""

    part: Part
    index: int
    conjunct: Conjunct
    node: Node

    @property
    def fixed(self) -> bool:
        return self.conjunct.origin.kind in FIXED_KINDS


class Selection:
    """Every conjunct of ``game`` as a BDD in one manager (``full`` is the whole game)."""

    def __init__(self, game: GR1Game, backend: str | None = None) -> None:
        self.game = game
        self.full = build_symbolic(game, backend)
        build = self.full.formula
        self.items: tuple[Item, ...] = tuple(
            Item(
                part,
                k,
                c,
                _goal_node(self.full, c) if part.endswith("liveness") else build(c.formula),
            )
            for part in PARTS
            for k, c in enumerate(game.part(part))
        )

    def of(self, part: Part) -> tuple[Item, ...]:
        return tuple(item for item in self.items if item.part == part)

    def symbolic(self, keep: Iterable[Item]) -> SymbolicGame:
        """The symbolic game of the conjuncts ``keep`` (generated constraints are always kept)."""
        chosen = set(keep) | {item for item in self.items if item.fixed}
        true = self.full.bdd.true

        def nodes(part: Part) -> list[Node]:
            return [item.node for item in self.items if item.part == part and item in chosen]

        def keep_game(part: Part) -> tuple[Conjunct, ...]:
            return tuple(i.conjunct for i in self.items if i.part == part and i in chosen)

        sub_game = replace(
            self.game,
            env_init=keep_game("env_init"),
            sys_init=keep_game("sys_init"),
            env_safety=keep_game("env_safety"),
            sys_safety=keep_game("sys_safety"),
            env_liveness=keep_game("env_liveness"),
            sys_liveness=keep_game("sys_liveness"),
        )
        sys_parts = nodes("sys_safety")
        return replace(
            self.full,
            game=sub_game,
            env_init=conjoin(nodes("env_init"), true),
            sys_init=conjoin(nodes("sys_init"), true),
            env_trans=conjoin(nodes("env_safety"), true),
            sys_trans=conjoin(sys_parts, true),
            sys_trans_parts=tuple(sys_parts),
            env_goals=tuple(nodes("env_liveness")) or (true,),
            sys_goals=tuple(nodes("sys_liveness")) or (true,),
        )


def _goal_node(g: SymbolicGame, c: Conjunct) -> Node:
    """A liveness conjunct as a transition formula, read in the next state when it has no ``next``
    (as the solver reads it)."""
    has_next = any(primed for _, primed in variables(c.formula))
    return g.formula(c.formula, primed=not has_next)
