"""The strategy executor (thesis §3.3, Algorithm 3-3), event-driven.

It holds the strategy automaton and the sensed values, and on every wake-up (from its controller) or
environment change (from the EnvManager, handled as soon as it arrives, not at the next poll) it:

1. reacts to an environment change: picks the successor of the current state that matches the new
   sensed values (Algorithm 3-1) and retargets the actions in progress;
2. checks whether the actions of the transition in progress have finished (``Act`` flag 1 / 3);
3. when they all have, commits the new state (``SHOW_TRANSITION``), picks the next one and starts its
   actions (Algorithm 3-2).

When no successor matches (the environment broke an assumption) it emits ``ASSUMPTION_VIOLATED``
naming the assumption's sentence, and applies the mission's policy: ``hold`` (stay, stop moving),
``stop`` (pause the mission) or ``continue`` (jump to the closest state matching the sensed values).

``LOAD_STRATEGY`` reads, parses and checks the new strategy in a worker thread
(:meth:`~fprimepy.core.clock.Clock.to_thread`), so the rest of the deployment keeps running (the
executor's own messages wait for it). It refuses, with ``STRATEGY_REFUSED`` and EXECUTION_ERROR,
a path that is not a regular file (a FIFO, ``/dev/zero``), a file over :data:`MAX_STRATEGY_BYTES`,
one that is not a strategy, and a strategy with a state that cannot go on: no successor, or none
for some values of the executor's sensors that its environment assumptions allow
(:func:`~fprimepy.components.mission.strategy.find_gap`). The old strategy runs until the new one
is accepted.
"""

from __future__ import annotations

import codecs
import gc
import random
import re
import threading
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, NoReturn

from fprimepy import (
    U32,
    ActiveComponent,
    CmdResponse,
    CommandError,
    Severity,
    String,
    async_input,
    command,
    event,
    output,
    telemetry,
)
from fprimepy.components.mission import strategy as strat
from fprimepy.components.mission.ports import (
    ACT_START,
    ACT_STARTED,
    ACT_STOP,
    ACT_STOPPED,
    CTRL_PAUSE,
    CTRL_RESET,
    CTRL_START,
    Act,
    Callback,
    EnvSet,
    ExeCtrl,
    Move,
    Signal,
    Wake,
)
from fprimepy.errors import InputError, Location
from fprimepy.files import FileRefusedError, read_limited
from fprimepy.logic import AutState, Formula, Strategy, SymbolicAutomaton
from fprimepy.logic.formula import evaluate

__all__ = ("MAX_STRATEGY_BYTES", "Assumption", "Executor", "Policy", "SignalRule")

Policy = Literal["hold", "stop", "continue"]
MAX_ACTIONS = 16
MAX_STRATEGY_BYTES = 64 << 20  # 64 MiB: the largest strategy file the executor reads
_JSON = re.compile(r"\s*\{")


@dataclass(frozen=True)
class Checked:
    """A strategy file read and checked by LOAD_STRATEGY: the automaton unless refused, the gap
    that refused it, and its state equal to the current one."""

    aut: Strategy | None
    gap: strat.Gap | None
    same: int | None


@dataclass(frozen=True)
class Assumption:
    """An environment safety assumption, with the sentence it came from."""

    text: str
    formula: Formula


@dataclass(frozen=True)
class SignalRule:
    """Collaboration: this robot's ``proposition`` drives another robot's sensor ``name``.

    ``on="change"``: every change of the proposition is sent (its new value); ``on="finished"``: when
    the action ``proposition`` finishes, ``value`` is sent. The signal goes out of
    ``signalOut[index]``, with this robot's region when ``with_region`` (a wake-up carrying a value).
    """

    proposition: str
    name: str
    index: int = 0
    with_region: bool = False
    on: Literal["change", "finished"] = "change"
    value: bool = True


class Executor(ActiveComponent):
    """Runs one robot's strategy automaton; one instance per robot."""

    callbackOut = output(Callback)
    startOut = output(Act)
    moveOut = output(Move)
    actOut = output(Act, size=MAX_ACTIONS)
    signalOut = output(Signal, size=4)
    targetOut = output(Signal, size=MAX_ACTIONS)

    CurrentState = telemetry(U32, id=0, update="on_change")
    CurrentRegion = telemetry(String[40], id=1, update="on_change")
    Goal = telemetry(U32, id=2, update="on_change")
    ActiveActions = telemetry(String[200], id=3, update="on_change")

    def __init__(
        self,
        name: str,
        *,
        mission: str = "",
        automaton: Strategy | None = None,
        strategy: str | None = None,
        spec: str = "",
        sensors: Sequence[str] = (),
        actions: Sequence[str] = (),
        customs: Sequence[str] = (),
        region_names: Mapping[str, Sequence[str]] | None = None,
        assumptions: Sequence[Assumption] = (),
        policy: Policy = "hold",
        seed: int | None = None,
        signals: Sequence[SignalRule] = (),
        signal_sensors: Mapping[str, str] | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        if len(actions) > MAX_ACTIONS:
            raise ValueError(f"{name}: at most {MAX_ACTIONS} actions, not {len(actions)}")
        if policy not in ("hold", "stop", "continue"):
            raise ValueError(f"{name}: policy must be hold, stop or continue, not {policy!r}")
        self.mission = mission or name
        self.strategy_path = strategy
        self.spec = spec
        self.aut: Strategy | None = automaton
        self.sensor_names = tuple(sensors)
        self.action_names = tuple(actions)
        self.custom_names = tuple(customs)
        self.region_names = {k: tuple(v) for k, v in (region_names or {}).items()}
        self.assumptions = tuple(assumptions)
        self.policy: Policy = policy
        self.rng = random.Random(seed) if seed is not None else None
        self.signals = tuple(signals)
        self.signal_sensors = dict(signal_sensors or {})
        self.sensed: dict[str, bool] = dict.fromkeys(self.sensor_names, False)
        self.target_region: str | None = None  # a region received with a collaboration signal
        self.reset_state()

    def reset_state(self) -> None:
        self.current: int | None = None
        self.target: int | None = None
        self.on: set[str] = set()
        self.pending_start: set[str] = set()
        self.pending_stop: set[str] = set()
        self.running = False
        self.started = False
        self.env_changed = False
        self._violation: tuple[int, tuple[bool, ...]] | None = None
        self._sent: dict[str, bool] = {}  # the last value sent for each "change" signal
        self.steps = 0

    # -------------------------------------------------------------- setup
    def setup(self) -> None:
        if self.aut is None and self.strategy_path:
            self.aut = self._load(self.strategy_path)

    def _load(self, path: str) -> Strategy:
        """Read and parse a strategy file (blocking: at setup, or in a worker thread): an
        explicit automaton (``.json``, ``.aut``) or a symbolic strategy (``.bdd.json``).

        Raises:
            InputError: if it is not a regular file of at most :data:`MAX_STRATEGY_BYTES` (a
                :class:`~fprimepy.files.FileRefusedError`) or not a strategy.
        """
        from fprimepy.formats import (
            from_bdd_json,
            from_json,
            is_bdd_json,
            parse_aut_text,
            spec_sensors,
        )

        data = read_limited(path, MAX_STRATEGY_BYTES)
        with _collector_paused(len(data)):
            text = _text(data, path)
            del data
            if is_bdd_json(text):
                return from_bdd_json(text, file=path)
            if Path(path).suffix.lower() == ".json" or _JSON.match(text):
                return from_json(text, file=path)
            env = self.sensor_names or None
            spec = Path(path).with_suffix(".spec")
            if env is None and spec.is_file():  # LTLMoP's convention: the sensors of the .spec
                env = spec_sensors(_text(read_limited(spec, MAX_STRATEGY_BYTES), str(spec)))
            return parse_aut_text(text, env_vars=env, file=path)

    def _load_checked(self, path: str, now: AutState | None) -> Checked:
        """:meth:`_load`, checked (blocking: in a worker thread, which also frees a refused
        strategy): where it could not go on, and its lowest state equal to ``now`` (inputs and
        outputs), if any."""
        aut = self._load(path)
        gap = strat.find_gap(aut, self.sensor_names, [a.formula for a in self.assumptions])
        if gap is not None:
            return Checked(None, gap, None)
        same = None
        if now is not None and isinstance(aut, SymbolicAutomaton):
            same = aut.find(now.inputs, now.outputs)
        elif now is not None:
            inputs, outputs = dict(now.inputs), dict(now.outputs)
            same = min(
                (
                    sid
                    for sid, s in aut.states.items()
                    if dict(s.inputs) == inputs and dict(s.outputs) == outputs
                ),
                default=None,
            )
        return Checked(aut, None, same)

    # -------------------------------------------------------------- control
    @async_input(ExeCtrl)
    async def exeCtrlIn(self, index: int, control: int) -> None:
        if control == CTRL_START:
            await self._start_mission()
        elif control == CTRL_PAUSE:
            if self.running:
                self.running = False
                self.STOP_RECV(self.mission)
        elif control == CTRL_RESET:
            self._stop_all()
            self.reset_state()
            self.RESET_RECV(self.mission)
        else:
            raise ValueError(f"unknown control id {control} (0 start, 1 pause, 2 reset)")

    async def _start_mission(self) -> None:
        if self.aut is None:
            raise RuntimeError(f"{self.name} has no strategy to run")
        if self.running:
            return
        if self.current is None:
            self.INIT_SUCC(self.mission, self.spec)
        self.running = True
        self.START_RECV(self.mission)
        if not self.started:
            await self._take_off()
            self.started = True
            first = strat.initial_state(self.aut, self.sensed)
            if first is None:
                self.NO_INITIAL_STATE(self.mission, self._sensor_text(self.sensed))
                self.running = False
                return
            self._commit(first)
            self._begin(first, move=False)
            self.pending_start.clear()
            self._plan()
        else:
            self._step()

    async def _take_off(self) -> None:
        if not self.startOut.is_connected():
            return
        self.startOut(ACT_START)
        while not self.startOut(ACT_STARTED):
            await self.clock.sleep(0.05)

    # -------------------------------------------------------------- the step (Algorithm 3-3)
    @async_input(Wake)
    def wakeIn(self, index: int, cycle: int) -> None:
        if self.running:
            self._step()
        if self.callbackOut.is_connected():
            self.callbackOut(cycle)

    @async_input(EnvSet, priority=10)
    def envSetIn(self, index: int, sensor: str, value: bool) -> None:
        if sensor not in self.sensed:
            return  # another robot's sensor: the EnvManager broadcasts to every executor
        if self.sensed[sensor] == value:
            return
        self.sensed[sensor] = value
        self.env_changed = True
        self.ENV_UPDATE(self.mission, sensor, int(value))
        if self.running:
            self._step()

    @async_input(Signal, priority=10)
    def signalIn(self, index: int, name: str, value: bool, region: str) -> None:
        if region:
            self.target_region = region
            for i in range(len(self.action_names)):
                if self.targetOut.is_connected(i):
                    self.targetOut[i](name, value, region)
        sensor = self.signal_sensors.get(name, name)
        self.envSetIn(index, sensor, value)

    def _step(self) -> None:
        assert self.aut is not None
        self.steps += 1
        if self.current is None:
            return
        if self.env_changed:
            self.env_changed = False
            self._plan()
            return
        if self.target is None:
            self._plan()
            return
        if self._transition_done():
            self._commit(self.target)
            self._plan()

    def _plan(self) -> None:
        """Pick the successor of the current state for the sensed values and start its actions."""
        assert self.aut is not None and self.current is not None
        nxt = strat.next_state(self.aut, self.current, self.sensed, self.rng)
        if nxt is None:
            self._violated()
            return
        self._violation = None
        self.target = nxt
        self._begin(nxt)

    def _begin(self, nxt: int, *, move: bool = True) -> None:
        """Command the actions and the motion of the transition to ``nxt`` (Algorithm 3-2).

        The comparison is with what is commanded now, not with the current state, so a transition
        retargeted by an environment change stops what the new target no longer needs.
        """
        assert self.aut is not None
        want = self.aut.states[nxt].outputs
        for action in self.action_names:
            if want.get(action, False) and action not in self.on:
                self.on.add(action)
                self.pending_stop.discard(action)
                self.pending_start.add(action)
                self._act(action, ACT_START)
            elif not want.get(action, False) and action in self.on:
                self.on.discard(action)
                self.pending_start.discard(action)
                self.pending_stop.add(action)
                self._act(action, ACT_STOP)
        region = self.aut.region(nxt)
        if move and region is not None and self.moveOut.is_connected():
            self.moveOut(ACT_START, region)
        self._signal_changes(nxt)
        self.ActiveActions.write(",".join(a for a in self.action_names if a in self.on))

    def _transition_done(self) -> bool:
        assert self.aut is not None and self.target is not None
        finished = {a for a in self.pending_start if self._act(a, ACT_STARTED)}
        self.pending_start -= finished
        for action in sorted(finished):
            self._signal_finished(action)
        self.pending_stop = {a for a in self.pending_stop if not self._act(a, ACT_STOPPED)}
        done = not self.pending_start and not self.pending_stop
        region = self.aut.region(self.target)
        if region is not None and self.moveOut.is_connected():
            done = bool(self.moveOut(ACT_STARTED, region)) and done
        return done

    def _act(self, action: str, flag: int) -> bool:
        index = self.action_names.index(action)
        if not self.actOut.is_connected(index):
            return True
        return bool(self.actOut[index](flag))

    def _stop_all(self) -> None:
        for action in sorted(self.on):
            self._act(action, ACT_STOP)
        self.on.clear()
        self.pending_start.clear()
        self.pending_stop.clear()
        if self.moveOut.is_connected():
            self.moveOut(ACT_STOP, "")

    def _commit(self, state: int) -> None:
        assert self.aut is not None
        self.current, self.target = state, None
        s = self.aut.states[state]
        self.CurrentState.write(state)
        self.Goal.write(s.rank)
        region = self.aut.region(state)
        if region is not None:
            self.CurrentRegion.write(region)
        self.SHOW_TRANSITION(self.mission, state, self.describe(state))

    def _signal_changes(self, nxt: int) -> None:
        """Send the "change" signals whose proposition the commanded state ``nxt`` changes."""
        assert self.aut is not None
        after = self.aut.states[nxt]
        for rule in self.signals:
            if rule.on != "change":
                continue
            now = after.value(rule.proposition)
            was = self._sent.get(rule.name)
            self._sent[rule.name] = now
            if was is None or was == now:
                continue
            if self.signalOut.is_connected(rule.index):
                here = self.current if self.current is not None else nxt
                region = (self.aut.region(here) or "") if rule.with_region else ""
                self.signalOut[rule.index](rule.name, now, region)
                self.SIGNAL_SENT(self.mission, rule.name, int(now), region)

    def _signal_finished(self, action: str) -> None:
        assert self.aut is not None
        for rule in self.signals:
            if (
                rule.on == "finished"
                and rule.proposition == action
                and self.signalOut.is_connected(rule.index)
            ):
                region = (
                    (self.aut.region(self.current) or "")
                    if rule.with_region and self.current is not None
                    else ""
                )
                self.signalOut[rule.index](rule.name, rule.value, region)
                self.SIGNAL_SENT(self.mission, rule.name, int(rule.value), region)

    # -------------------------------------------------------------- assumption violations
    def _violated(self) -> None:
        assert self.aut is not None and self.current is not None
        situation = (self.current, tuple(self.sensed.values()))
        if situation == self._violation:
            return  # reported already; planning is retried on every wake-up
        self._violation = situation
        broken = self.broken_assumption()
        self.ASSUMPTION_VIOLATED(
            self.mission, self.current, self._sensor_text(self.sensed), broken, self.policy
        )
        if self.policy == "stop":
            self._stop_all()
            self.running = False
            self.STOP_RECV(self.mission)
        elif self.policy == "hold":
            if self.moveOut.is_connected():
                self.moveOut(ACT_STOP, "")
            self.target = None
        else:
            closest = strat.closest_state(self.aut, self.aut.states[self.current], self.sensed)
            if closest is None:
                self.target = None
                return
            self._commit(closest)
            self._plan()

    def broken_assumption(self) -> str:
        """The sentence of the first environment assumption the sensed values violate, if known."""
        assert self.aut is not None and self.current is not None
        state = self.aut.states[self.current]
        current = {**dict(state.inputs), **dict(state.outputs)}
        for assumption in self.assumptions:
            try:
                if not evaluate(assumption.formula, current, dict(self.sensed)):
                    return assumption.text
            except KeyError:
                continue
        return "an environment assumption"

    # -------------------------------------------------------------- strategy reload
    @command(opcode=0, kind="async")
    async def LOAD_STRATEGY(self, path: String[200]) -> None:
        """Replace the strategy, keeping the run going from the equivalent state."""
        now = (
            self.aut.states[self.current]
            if self.aut is not None and self.current is not None
            else None
        )
        try:
            checked = await self.clock.to_thread(self._load_checked, path, now)
        except FileRefusedError as exc:
            self._refuse(path, exc.reason)
        except InputError as exc:
            line = exc.location.line if exc.location is not None else None
            self._refuse(path, f"not a strategy: {f'line {line}: ' if line else ''}{exc.message}")
        except Exception as exc:
            self._refuse(path, f"cannot read it: {type(exc).__name__}: {exc}")
        if checked.gap is not None:
            self._refuse(path, f"{checked.gap.reason}: the robot would stop there")
        assert checked.aut is not None
        if now is None:
            self.aut = checked.aut
            self.STRATEGY_LOADED(self.mission, path, 0)
            return
        if checked.same is None:
            self._refuse(path, f"no state matches the current state #{self.current}")
        self.aut = checked.aut
        self._commit(checked.same)
        self.STRATEGY_LOADED(self.mission, path, checked.same)
        if self.running:
            self._plan()

    def _refuse(self, path: str, reason: str) -> NoReturn:
        self.STRATEGY_REFUSED(self.mission, path, reason[:200])
        raise CommandError(CmdResponse.EXECUTION_ERROR, reason)

    # -------------------------------------------------------------- texts
    def describe(self, state: int) -> str:
        """``@Sensor: enemy[0] ...; @Action: ...; @Customs: ...; @Region: p12(down)``."""
        assert self.aut is not None
        s = self.aut.states[state]

        def flags(names: Sequence[str]) -> str:
            return " ".join(
                f"{n}[{int(s.value(n))}]" for n in names if n in s.inputs or n in s.outputs
            )

        region = self.aut.region(state)
        where = ""
        if region is not None:
            names = [r for r in self.region_names.get(region, ()) if r != region]
            where = f"{region}({','.join(names)})" if names else region
        return (
            f"@Sensor: {flags(self.sensor_names)}; @Action: {flags(self.action_names)}; "
            f"@Customs: {flags(self.custom_names)}; @Region: {where}"
        )

    @staticmethod
    def _sensor_text(sensed: Mapping[str, bool]) -> str:
        return " ".join(f"{k}[{int(v)}]" for k, v in sensed.items())

    @event(
        Severity.ACTIVITY_HI,
        "[{}] Strategy initializes successfully. Specification is located at: [{}]",
        id=0,
    )
    def INIT_SUCC(self, mission: String[40], spec: String[200]) -> None: ...

    @event(Severity.ACTIVITY_HI, "[{}] State #{} === {}.", id=1)
    def SHOW_TRANSITION(self, mission: String[40], state: U32, text: String[400]) -> None: ...

    @event(Severity.ACTIVITY_HI, ">> [{}] Environment Sensor Updates: {} = {}", id=2)
    def ENV_UPDATE(self, mission: String[40], sensor: String[40], value: U32) -> None: ...

    @event(Severity.ACTIVITY_HI, "[{}] Simulation Starts --", id=3)
    def START_RECV(self, mission: String[40]) -> None: ...

    @event(Severity.ACTIVITY_HI, "[{}] Simulation Stopped --", id=4)
    def STOP_RECV(self, mission: String[40]) -> None: ...

    @event(Severity.ACTIVITY_HI, "[{}] Simulation Reset --", id=5)
    def RESET_RECV(self, mission: String[40]) -> None: ...

    @event(
        Severity.WARNING_HI,
        '[{}] No successor of state #{} matches {}: the environment broke "{}"; policy: {}',
        id=6,
    )
    def ASSUMPTION_VIOLATED(
        self,
        mission: String[40],
        state: U32,
        sensed: String[200],
        assumption: String[200],
        policy: String[10],
    ) -> None: ...

    @event(Severity.WARNING_HI, "[{}] No initial state matches {}; unable to execute", id=7)
    def NO_INITIAL_STATE(self, mission: String[40], sensed: String[200]) -> None: ...

    @event(Severity.ACTIVITY_HI, "[{}] Strategy {} loaded; continuing from state #{}", id=8)
    def STRATEGY_LOADED(self, mission: String[40], path: String[200], state: U32) -> None: ...

    @event(Severity.ACTIVITY_HI, "[{}] Signal {} = {} sent (region {})", id=10)
    def SIGNAL_SENT(
        self, mission: String[40], name: String[40], value: U32, region: String[40]
    ) -> None: ...

    @event(Severity.WARNING_HI, "[{}] Strategy {} refused: {}", id=9)
    def STRATEGY_REFUSED(
        self, mission: String[40], path: String[200], reason: String[200]
    ) -> None: ...


_PIECE = 1 << 20


def _text(data: bytes, path: str) -> str:
    """``data`` decoded as strict UTF-8, a MiB at a time (so that a thread decoding a large file
    does not hold the interpreter lock for long)."""
    decoder = codecs.getincrementaldecoder("utf-8")()
    parts: list[str] = []
    for start in range(0, len(data), _PIECE):
        try:
            parts.append(decoder.decode(data[start : start + _PIECE]))
        except UnicodeDecodeError as exc:
            at = start - len(decoder.getstate()[0]) + exc.start
            raise InputError(
                f"not UTF-8 text (byte {at} is {data[at]:#04x})", Location(path)
            ) from None
    try:
        parts.append(decoder.decode(b"", final=True))
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text (it ends inside a character)", Location(path)) from None
    return "".join(parts)


_BIG = 1 << 20  # a strategy file this large is built with the collector paused
_gc_lock = threading.Lock()
_gc_paused = 0  # loads in progress that paused the cyclic garbage collector
_gc_was_enabled = False


@contextmanager
def _collector_paused(size: int) -> Iterator[None]:
    """For a strategy file of ``size`` bytes over :data:`_BIG`: no cyclic garbage collection while
    it is built (by LOAD_STRATEGY's worker thread, or at setup), and what was built frozen
    (:func:`gc.freeze`) when it was.

    Each collection scans the whole young heap holding the interpreter lock: building a large
    automaton (a million objects) would stall the event loop for a fraction of a second at each
    collection, and so would the first collection after it. The automaton makes no reference
    cycles (it is freed by reference counting), so the collector has nothing to find in it. The
    collector runs again (if it did) when the last load ends.
    """
    global _gc_paused, _gc_was_enabled
    if size <= _BIG:
        yield
        return
    with _gc_lock:
        if _gc_paused == 0:
            _gc_was_enabled = gc.isenabled()
            gc.disable()
        _gc_paused += 1
    try:
        yield
        gc.freeze()
    finally:
        with _gc_lock:
            _gc_paused -= 1
            if _gc_paused == 0 and _gc_was_enabled:
                gc.enable()
