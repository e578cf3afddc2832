"""``explain``: replay the environment's counterstrategy against the user (LTLMoP's Mopsy).

fprimepy plays the environment with its winning counterstrategy; the user plays the robot by typing
the next values of the system's propositions (``region=porch attack=1``, or a piece:
``region=p3``; unnamed ones keep their values). A move that breaks the robot's safety is refused with the sentences it violates; when the
robot has no allowed move left, the game ends with "Checkmate: no possible system moves."
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping, Sequence

from rich.console import Console

from fprimepy.logic import GR1Game, RegionEncoding
from fprimepy.logic.formula import evaluate
from fprimepy.logic.places import PlaceNames
from fprimepy.synth.diagnosis.counterstrategy import (
    Counterstrategy,
    Memory,
    compute_counterstrategy,
)
from fprimepy.synth.diagnosis.diagnose import diagnose
from fprimepy.synth.diagnosis.selection import Selection
from fprimepy.synth.fixpoint import Semantics

__all__ = ("EXIT_NO_STRATEGY", "explain")

EXIT_NO_STRATEGY = 3
_SHOWN_MOVES = 8
_PROMPT = "your move> "
_HELP = (
    "Type the robot's next values, e.g. 'region=p3 attack=1' (unnamed propositions keep their "
    "values; an empty line changes nothing); 'moves' lists allowed moves; 'quit' ends."
)

Valuation = dict[str, bool]


class _Board:
    """How the game's values are shown and typed.

    ``region_names`` maps the user's region names to the pieces of the decomposed map (LTLMoP's
    RegionMapping): a name made of one piece can be typed instead of the piece, and pieces are
    shown by the names they belong to (``porch``; ``left (p1)`` when the piece matters).
    """

    def __init__(self, game: GR1Game, region_names: Mapping[str, Sequence[str]]) -> None:
        self.game = game
        self.enc: RegionEncoding | None = game.region_encoding
        self.bits = set(self.enc.bits) if self.enc is not None else set()
        self.props = [v for v in game.sys_vars if v not in self.bits]
        self.places = PlaceNames(region_names)
        self.aliases = {name: tuple(pieces) for name, pieces in region_names.items() if pieces}

    def region_text(self, values: Valuation) -> str:
        """``region=porch``; ``region=left (p1)`` for a piece of a split region."""
        assert self.enc is not None
        piece = self.enc.region_of(values)
        return f"region={self.places.name(piece)}" if piece is not None else "region=?"

    def region_values(self, raw: str) -> Valuation | str:
        assert self.enc is not None
        if raw in self.enc.regions:
            return self.enc.valuation_of(raw)
        pieces = self.aliases.get(raw) or self.places.pieces(raw) or None
        if pieces is not None and len(pieces) == 1:
            return self.enc.valuation_of(pieces[0])
        if pieces is not None:
            return f"region {raw!r} is split into {', '.join(pieces)}: name one of them"
        choices = [*self.enc.regions, *self.aliases]
        return f"unknown region {raw!r}{_hint(raw, choices)}"

    def env_text(self, values: Valuation) -> str:
        return " ".join(f"{v}={int(values[v])}" for v in self.game.env_vars) or "(no sensors)"

    def sys_text(self, values: Valuation) -> str:
        parts = []
        if self.enc is not None:
            parts.append(self.region_text(values))
        parts += [f"{v}={int(values[v])}" for v in self.props]
        return " ".join(parts) or "(no outputs)"

    def parse(self, line: str, current: Valuation) -> Valuation | str:
        """The system values ``line`` asks for, or a message saying what is wrong with it."""
        values = {v: current[v] for v in self.game.sys_vars}
        names = self.props + (["region"] if self.enc is not None else [])
        for token in line.replace(",", " ").split():
            name, sep, raw = token.partition("=")
            if not sep:
                return f"expected name=value, got {token!r}"
            if name == "region" and self.enc is not None:
                region = self.region_values(raw)
                if isinstance(region, str):
                    return region
                values.update(region)
                continue
            if name not in self.props:
                if name in self.game.env_vars:
                    return f"{name!r} is a sensor: the environment sets it"
                return f"unknown proposition {name!r}{_hint(name, names)}"
            if raw.lower() not in ("0", "1", "true", "false"):
                return f"value of {name!r} must be 0 or 1, not {raw!r}"
            values[name] = raw.lower() in ("1", "true")
        return values


def _hint(word: str, choices: list[str] | tuple[str, ...]) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


class _Replay:
    def __init__(
        self,
        game: GR1Game,
        cs: Counterstrategy,
        console: Console,
        read: Callable[[str], str],
        *,
        safety_only: bool,
        region_names: Mapping[str, Sequence[str]],
    ) -> None:
        self.game, self.cs, self.console, self.read = game, cs, console, read
        self.board = _Board(game, region_names)
        self.safety_only = safety_only

    def say(self, text: str) -> None:
        self.console.print(text, markup=False, highlight=False)

    def violated(self, cur: Valuation, nxt: Valuation) -> list[str]:
        return [
            str(c.origin)
            for c in self.game.sys_safety
            if not evaluate(c.formula, dict(cur), dict(nxt))
        ]

    def run(self, start: Valuation) -> int:
        state, mem = start, self.cs.memory(start)
        self.goal_banner(mem)
        self.say(f"Start: sensors {self.board.env_text(state)}; robot {self.board.sys_text(state)}")
        while True:
            env_next = self.cs.env_move(state, mem)
            self.say(f"Environment: {self.board.env_text(env_next)}")
            answers = list(self.cs.sys_answers(state, env_next))
            if not answers:
                self.say("Checkmate: no possible system moves.")
                return EXIT_NO_STRATEGY
            chosen = self.ask(state, env_next, answers)
            if chosen is None:
                self.say("Replay ended.")
                return EXIT_NO_STRATEGY
            nxt = env_next | chosen
            if self.cs.goal_holds(mem.j, state, nxt):
                self.say("Goal reached, but the environment is not done with you.")
            new_mem = self.cs.advance(state, nxt, mem)
            if new_mem.j != mem.j and not self.safety_only:
                self.goal_banner(new_mem)
            state, mem = nxt, new_mem
            self.say(f"Robot: {self.board.sys_text(state)}")

    def goal_banner(self, mem: Memory) -> None:
        goals = self.game.sys_liveness
        if goals and mem.j < len(goals) and not self.safety_only:
            self.say(f"Your goal: {goals[mem.j].origin}")
        else:
            self.say("Your goal: keep every safety sentence")

    def ask(
        self, state: Valuation, env_next: Valuation, answers: list[Valuation]
    ) -> Valuation | None:
        while True:
            try:
                line = self.read(_PROMPT).strip()
            except (EOFError, KeyboardInterrupt):
                return None
            if line in ("quit", "q", "exit"):
                return None
            if line in ("moves", "?", "help"):
                self.say(_HELP)
                shown = answers[:_SHOWN_MOVES]
                self.say("Allowed moves: " + "; ".join(self.board.sys_text(a) for a in shown))
                if len(answers) > _SHOWN_MOVES:
                    self.say(f"... and {len(answers) - _SHOWN_MOVES} more")
                continue
            parsed = self.board.parse(line, state)
            if isinstance(parsed, str):
                self.say(f"Invalid input: {parsed}")
                continue
            broken = self.violated(state, env_next | parsed)
            if broken:
                self.say("Invalid move because it violates: " + "; ".join(broken))
                continue
            return parsed


def explain(
    game: GR1Game,
    *,
    semantics: Semantics = "standard",
    console: Console | None = None,
    read: Callable[[str], str] = input,
    backend: str | None = None,
    region_names: Mapping[str, Sequence[str]] | None = None,
) -> int:
    """Print the diagnosis, then let the user play the robot against the counterstrategy.

    ``region_names`` (e.g. ``CompiledSpec.regions.mapping``) shows the robot's place by the map's
    region names (``region=porch``; ``region=left (p1)`` for a piece of a split region) and lets
    the user type them for the decomposed pieces.

    Returns 0 when the game is realizable (there is nothing to replay), else 3 (the exit code of a
    specification without a strategy) once the robot is checkmated or the user quits.
    """
    out = console if console is not None else Console(highlight=False, soft_wrap=True)
    diagnosis = diagnose(game, semantics=semantics, backend=backend)
    out.print(diagnosis)
    if diagnosis.agent != "system":
        out.print("A strategy exists: there is no counterstrategy to replay.", markup=False)
        return 0
    sel = Selection(game, backend)
    cs = compute_counterstrategy(sel.full, semantics)
    starts = cs.initial_states()
    if not starts:
        # unrealizable without a losing state: the environment starts where the robot cannot
        dead = cs.initial_deadlock()
        if dead is not None:
            sensors = _Board(game, {}).env_text(dead)
            out.print(f"Start: sensors {sensors}", markup=False, highlight=False)
        out.print("Checkmate: no possible initial system state.", markup=False, highlight=False)
        return EXIT_NO_STRATEGY
    replay = _Replay(
        game,
        cs,
        out,
        read,
        safety_only=diagnosis.cause != "livelock",
        region_names=region_names or {},
    )
    return replay.run(starts[0])
