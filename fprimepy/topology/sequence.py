"""Plain-text command sequences: parse everything first, then run each command at its time.

::

    ; a comment (``#`` works too), blank lines are ignored
    R00:00:01.000 cmdDisp.CMD_NO_OP                 ; one second after the previous command ended
    R00:00:00.5   signalGen.SignalGen_Settings 2.0, 0.5, SQUARE
    2026-346T05:00:00.000 counter.Counter_Set 7     ; absolute UTC, F Prime's year-day form
    2026-12-12T05:00:10Z cmdDisp.CMD_NO_OP_STRING "hello world"

A time is ``R`` + ``HH:MM:SS[.fff]`` (or seconds, ``R1.5``) relative to the end of the previous
command (the start of the sequence for the first), or an absolute UTC time compared with the
deployment's time tags. Both are F Prime times, U32 seconds: a relative time is at most
4294967295 s, an absolute one from 1970-001T00:00:00 to 2106-038T06:28:15; another is refused. A line that does not parse, names an unknown command, or has arguments
that do not fit is an :class:`~fprimepy.errors.InputError` at ``file:line:col``, raised before
anything is sent. A command that answers anything but OK stops the sequence (as F Prime's
``CmdSequencer`` does).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

from fprimepy.core.fw import CmdResponse
from fprimepy.errors import InputError, Location, brief
from fprimepy.reading import read_text
from fprimepy.topology.arguments import convert_argument, encode_args, split_arguments
from fprimepy.topology.dictionary import CommandDef, Dictionary

__all__ = ("Sequence", "SequenceResult", "Step", "load_sequence", "parse_sequence", "run_sequence")

_RELATIVE = re.compile(r"^R(?:(\d+):)?(?:(\d+):)?(\d+(?:\.\d*)?)$")
_DOY = re.compile(r"^(\d{4})-(\d{3})T(\d{2}):(\d{2}):(\d{2}(?:\.\d*)?)Z?$")
_ISO = re.compile(r"^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}(?:\.\d*)?(?:Z|[+-]\d{2}:\d{2})?$")


@dataclass(frozen=True)
class Step:
    """One command of a sequence: when, what, with which arguments, and where it was written."""

    line: int
    relative: bool
    time: float  # seconds after the previous command (relative) or since 1970 UTC (absolute)
    command: CommandDef
    values: tuple[Any, ...]
    args: bytes
    text: str

    @property
    def when(self) -> str:
        if self.relative:
            return f"R+{self.time:g}s"
        return datetime.fromtimestamp(self.time, UTC).isoformat().replace("+00:00", "Z")


@dataclass(frozen=True)
class Sequence:
    source: str
    steps: tuple[Step, ...]

    def __len__(self) -> int:
        return len(self.steps)


@dataclass
class SequenceResult:
    """How a run went: the response of each command sent, in order."""

    sequence: Sequence
    responses: list[tuple[Step, CmdResponse, float]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return len(self.responses) == len(self.sequence.steps) and all(
            r is CmdResponse.OK for _, r, _ in self.responses
        )

    @property
    def failed(self) -> tuple[Step, CmdResponse] | None:
        for step, response, _ in self.responses:
            if response is not CmdResponse.OK:
                return step, response
        return None


#: the longest relative time and the latest absolute time: F Prime's times are U32 seconds (and
#: microseconds), since 1970 for an absolute time (so from 1970-001T00:00:00 to 2106-038T06:28:15)
MAX_SECONDS = 2**32 - 1
_RELATIVE_RANGE = "a relative time is at most 4294967295 s (F Prime's times are U32 seconds)"
_ABSOLUTE_RANGE = (
    "an absolute time is from 1970-001T00:00:00 to 2106-038T06:28:15 (U32 seconds since 1970)"
)


class _OutOfRange(ValueError):
    """A time that reads well but is no F Prime time; ``str()`` says which times are."""


def _number(digits: str) -> float:
    """The value of a run of digits (with an optional fraction), refused past ~U32 range before
    converting (an integer of 5,000 digits is not converted, nor read as infinity)."""
    whole = digits.split(".", 1)[0].lstrip("0")
    if len(whole) > 10:
        raise _OutOfRange(_RELATIVE_RANGE)
    return float(digits) if "." in digits else int(digits or "0")


def _parse_time(token: str) -> tuple[bool, float] | None:
    """``(relative, seconds)`` of a time token, ``None`` if it is no time.

    Raises:
        _OutOfRange: for a time that is not one of F Prime's.
    """
    m = _RELATIVE.match(token)
    if m:
        a, b, s = m.groups()
        if a is not None and b is not None:
            seconds = _number(a) * 3600 + _number(b) * 60 + _number(s)
        elif a is not None:
            seconds = _number(a) * 60 + _number(s)
        else:
            seconds = _number(s)
        if seconds > MAX_SECONDS:
            raise _OutOfRange(_RELATIVE_RANGE)
        return True, float(seconds)
    m = _DOY.match(token)
    if m:
        year, day, hh, mm, ss = m.groups()
        leap = int(year) % 4 == 0 and (int(year) % 100 != 0 or int(year) % 400 == 0)
        if not 1 <= int(day) <= 365 + leap or int(hh) > 23 or int(mm) > 59 or float(ss) >= 61:
            return None
        if not 1970 <= int(year) <= 2106:
            raise _OutOfRange(_ABSOLUTE_RANGE)
        start = datetime(int(year), 1, 1, tzinfo=UTC)
        moment = start + timedelta(
            days=int(day) - 1, hours=int(hh), minutes=int(mm), seconds=float(ss)
        )
        return False, _in_range(moment.timestamp())
    if _ISO.match(token):
        try:
            moment = datetime.fromisoformat(token.replace("Z", "+00:00"))
        except ValueError:
            return None
        if moment.tzinfo is None:
            moment = moment.replace(tzinfo=UTC)
        try:
            stamp = moment.timestamp()
        except (ValueError, OverflowError):
            raise _OutOfRange(_ABSOLUTE_RANGE) from None
        return False, _in_range(stamp)
    return None


def _in_range(stamp: float) -> float:
    if not 0 <= stamp <= MAX_SECONDS:
        raise _OutOfRange(_ABSOLUTE_RANGE)
    return stamp


def _strip_comment(line: str) -> str:
    """The line without a ``;`` or ``#`` comment (outside double quotes)."""
    quoted = False
    for i, c in enumerate(line):
        if c == '"':
            quoted = not quoted
        elif c in ";#" and not quoted:
            return line[:i]
    return line


def parse_sequence(text: str, dictionary: Dictionary, source: str = "<sequence>") -> Sequence:
    """Every step of a sequence, checked against the dictionary.

    Raises:
        InputError: at ``source:line:col`` of the first bad line.
    """
    steps: list[Step] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        body = _strip_comment(raw)
        if not body.strip():
            continue

        def fail(message: str, col: int, number: int = number, raw: str = raw) -> InputError:
            return InputError(message, Location(source, number, col), source_line=raw)

        try:
            tokens = split_arguments(body)
        except ValueError as exc:
            raise fail("unterminated string", int(exc.args[1]) + 1) from None
        if not tokens:
            raise fail("a line is a time, a command and its arguments", 1)
        time_token = tokens[0]
        try:
            parsed = _parse_time(time_token.text)
        except _OutOfRange as exc:
            raise fail(
                f"time {brief(time_token.text)} is out of range: {exc}", time_token.col
            ) from None
        if parsed is None:
            raise fail(
                f"bad time {brief(time_token.text)}: expected R[HH:MM:]SS[.fff] (relative) or "
                "YYYY-DDDTHH:MM:SS / YYYY-MM-DDTHH:MM:SSZ (absolute UTC)",
                time_token.col,
            )
        if len(tokens) < 2:
            raise fail("a time needs a command after it", time_token.col + len(time_token.text))
        name_token = tokens[1]
        definition = dictionary.commands.get(name_token.text)
        if definition is None:
            err = dictionary_error(dictionary, name_token.text)
            raise fail(err, name_token.col)
        arg_tokens = tokens[2:]
        if len(arg_tokens) != len(definition.args):
            col = (
                arg_tokens[len(definition.args)].col
                if len(arg_tokens) > len(definition.args)
                else (len(body.rstrip()) + 1)
            )
            raise fail(
                f"{definition.name} takes {len(definition.args)} argument(s), got "
                f"{len(arg_tokens)}: {definition.signature}",
                col,
            )
        values = []
        for arg, token in zip(definition.args, arg_tokens, strict=True):
            try:
                values.append(convert_argument(arg, token.text))
            except ValueError as exc:
                raise fail(str(exc), token.col) from None
        relative, seconds = parsed
        steps.append(
            Step(
                number,
                relative,
                seconds,
                definition,
                tuple(values),
                encode_args(definition, values),
                raw.strip(),
            )
        )
    return Sequence(source, tuple(steps))


def dictionary_error(dictionary: Dictionary, name: str) -> str:
    try:
        dictionary.command(name)
    except InputError as exc:
        return exc.message
    return f"unknown command {name!r}"


def load_sequence(path: Path | str, dictionary: Dictionary) -> Sequence:
    """Read and check a sequence file.

    Raises:
        InputError: if it cannot be read or a line is bad.
    """
    p = Path(path)
    return parse_sequence(read_text(p, what="sequence"), dictionary, str(p))


Sender = Callable[[CommandDef, bytes], Any]  # returns an awaitable CmdResponse


async def run_sequence(
    sequence: Sequence,
    ground: Any,
    *,
    on_step: Callable[[Step, CmdResponse, float], None] | None = None,
) -> SequenceResult:
    """Run the steps in order on ``ground`` (a :class:`~fprimepy.gds.ground.Ground`, or
    anything with its ``now``, ``sleep`` and ``send_encoded``: the on-board sequencer), each at its
    time; stop at the first response that is not OK."""
    result = SequenceResult(sequence)
    for step in sequence.steps:
        if step.relative:
            await ground.sleep(step.time)
        else:
            delay = step.time - ground.now()
            if delay > 0:
                await ground.sleep(delay)
        sent_at = ground.now()
        response: CmdResponse = await ground.send_encoded(step.command, step.args)
        result.responses.append((step, response, sent_at))
        if on_step is not None:
            on_step(step, response, sent_at)
        if response is not CmdResponse.OK:
            break
    return result
