"""The abstract syntax of structured English: frozen dataclasses, each with its place in the file.

One :class:`Sentence` per line of the specification. Formulas over proposition names are
:data:`Expr` trees; conditions are :data:`Expr` trees whose atoms may also be tensed phrases
(:class:`Tensed`, "you are sensing fire") and edges (:class:`Edge`, "start of fire"). The tree says
what the user wrote; what it means (which part of the game, where ``next`` goes) is decided by
:mod:`fprimepy.spec.lowering`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, TypeAlias

__all__ = (
    "AfterEachTime",
    "And",
    "AtLeastOnce",
    "Between",
    "BoolConst",
    "Conditional",
    "Correspondence",
    "Corresponding",
    "Edge",
    "EnvInit",
    "Expr",
    "GoAndStay",
    "GroupDef",
    "Iff",
    "Implies",
    "Liveness",
    "Memory",
    "Name",
    "Near",
    "NextOf",
    "Not",
    "Or",
    "Plain",
    "Pos",
    "Quantified",
    "Requirement",
    "Safety",
    "Sentence",
    "Stay",
    "SysInit",
    "Tensed",
    "Toggle",
)


@dataclass(frozen=True)
class Pos:
    """1-based line and column in the specification file."""

    line: int
    column: int


# ----------------------------------------------------------------------------- expressions


@dataclass(frozen=True)
class Name:
    """A proposition, region or group name as written."""

    name: str
    pos: Pos


@dataclass(frozen=True)
class BoolConst:
    value: bool
    pos: Pos


@dataclass(frozen=True)
class Not:
    arg: Expr
    pos: Pos


@dataclass(frozen=True)
class And:
    args: tuple[Expr, ...]
    pos: Pos


@dataclass(frozen=True)
class Or:
    args: tuple[Expr, ...]
    pos: Pos


@dataclass(frozen=True)
class Implies:
    lhs: Expr
    rhs: Expr
    pos: Pos


@dataclass(frozen=True)
class Iff:
    lhs: Expr
    rhs: Expr
    pos: Pos


@dataclass(frozen=True)
class NextOf:
    """``next(φ)`` (raw LTL only)."""

    arg: Expr
    pos: Pos


@dataclass(frozen=True)
class Quantified:
    """``all G`` / ``any G`` / ``each G``."""

    quantifier: Literal["all", "any", "each"]
    group: str
    pos: Pos
    #: where the group's name is written
    group_pos: Pos | None = None


@dataclass(frozen=True)
class Corresponding:
    """``the corresponding G``: G's member that goes with the current ``each``/``any`` item."""

    group: str
    pos: Pos
    group_pos: Pos | None = None


@dataclass(frozen=True)
class Near:
    """``near R`` (distance ``None``: the default) or ``within D of R``."""

    region: str
    distance: float | None
    pos: Pos


@dataclass(frozen=True)
class Between:
    """``between A and B``."""

    first: str
    second: str
    pos: Pos


@dataclass(frozen=True)
class Tensed:
    """A condition phrase and its body: "you are (not) sensing φ", "you were in φ", or a bare φ.

    ``tense`` is ``"present"`` (the next state), ``"past"`` (the current state) or ``"bare"``
    (no phrase: the current state, as LTLMoP reads it); ``kind`` is what the phrase says the
    body is about (``"region"``, ``"sensor"``, ``"action"``, or ``"any"`` for a bare body).
    """

    tense: Literal["present", "past", "bare"]
    kind: Literal["region", "sensor", "action", "any"]
    negated: bool
    body: Expr
    pos: Pos


@dataclass(frozen=True)
class Edge:
    """``start of P`` (``!P & next(P)``) or ``end of P`` (``P & !next(P)``)."""

    kind: Literal["start", "end"]
    prop: Expr
    pos: Pos


Expr: TypeAlias = (
    Name
    | BoolConst
    | Not
    | And
    | Or
    | Implies
    | Iff
    | NextOf
    | Quantified
    | Corresponding
    | Near
    | Between
    | Tensed
    | Edge
)

# ----------------------------------------------------------------------------- requirements


@dataclass(frozen=True)
class Safety:
    """ "Always φ", "Do φ", "Always do φ", "Sense φ", "Always sense φ"."""

    body: Expr
    pos: Pos


@dataclass(frozen=True)
class Liveness:
    """ "Visit φ", "Go to φ", "Infinitely often (do|sense) φ", "Repeatedly φ"."""

    body: Expr
    pos: Pos


@dataclass(frozen=True)
class Stay:
    """ "Stay there"."""

    pos: Pos


@dataclass(frozen=True)
class GoAndStay:
    """ "Go to φ and stay there"."""

    body: Expr
    pos: Pos


@dataclass(frozen=True)
class AtLeastOnce:
    """ "Visit φ at least once"."""

    body: Expr
    pos: Pos


Requirement: TypeAlias = Safety | Liveness | Stay | GoAndStay | AtLeastOnce

# ----------------------------------------------------------------------------- sentences


@dataclass(frozen=True)
class EnvInit:
    """ "Env starts with φ" (``true``/``false`` for every sensor)."""

    body: Expr
    pos: Pos


@dataclass(frozen=True)
class SysInit:
    """ "Robot starts in R with φ" (either part may be absent)."""

    region: Expr | None
    props: Expr | None
    pos: Pos


@dataclass(frozen=True)
class Plain:
    """A requirement on its own line."""

    requirement: Requirement
    pos: Pos


@dataclass(frozen=True)
class Conditional:
    """ "If C then R" (``if``), "R unless C" (``unless``), "R if and only if C" (``iff``)."""

    kind: Literal["if", "unless", "iff"]
    condition: Expr
    requirement: Requirement
    pos: Pos


@dataclass(frozen=True)
class Memory:
    """ "P is set on φ and reset on ψ"."""

    target: Expr
    set_on: Expr
    reset_on: Expr
    pos: Pos


@dataclass(frozen=True)
class Toggle:
    """ "P is toggled on φ" / "P is toggled when φ"."""

    target: Expr
    condition: Expr
    pos: Pos


@dataclass(frozen=True)
class AfterEachTime:
    """ "After each time C, visit R"."""

    condition: Expr
    goal: Expr
    pos: Pos


@dataclass(frozen=True)
class GroupDef:
    """ "Group G is a, b, c": members are names or locative phrases."""

    name: str
    members: tuple[Expr, ...]
    pos: Pos


@dataclass(frozen=True)
class Correspondence:
    """ "a1, a2 correspond to b1, b2"."""

    left: tuple[Name, ...]
    right: tuple[Name, ...]
    pos: Pos


Sentence: TypeAlias = (
    EnvInit
    | SysInit
    | Plain
    | Conditional
    | Memory
    | Toggle
    | AfterEachTime
    | GroupDef
    | Correspondence
)
