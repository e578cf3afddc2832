"""Events: ``@event`` turns a method stub into an emitter.

::

    @event(Severity.ACTIVITY_HI, "Gain set to {.2f}", throttle=5, every=10.0)
    def GainSet(self, gain: F32) -> None: ...

    self.GainSet(2.0)        # emits, time-tagged, through the component's logOut port

Format strings use F Prime's replacement fields (``{}``, ``{x}``, ``{o}``, ``{e}``, ``{f}``, ``{g}``,
``{.3f}``), one per argument. ``throttle=n`` suppresses the event after ``n`` emissions until
:meth:`~fprimepy.core.component.Component.throttle_clear` or, with ``every``, until that many seconds
have passed since the first emission of the window.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

from fprimepy.core.fw import Severity

__all__ = ("EventSpec", "event", "python_format")

F = TypeVar("F", bound=Callable[..., Any])

_FIELD = re.compile(r"\{([^{}]*)\}")


def python_format(fmt: str) -> str:
    """An F Prime format string as a :meth:`str.format` string (``{x}`` -> ``{:x}``)."""

    def convert(m: re.Match[str]) -> str:
        spec = m.group(1)
        return "{}" if spec == "" else "{:" + spec + "}"

    return _FIELD.sub(convert, fmt)


def format_fields(fmt: str) -> int:
    return len(_FIELD.findall(fmt))


@dataclass(frozen=True)
class EventSpec:
    """An event declared on a component class. ``id`` is relative to the instance's base id."""

    name: str
    severity: Severity
    format: str
    arguments: tuple[tuple[str, Any], ...]
    id: int | None = None
    throttle: int | None = None
    every: float | None = None
    description: str = ""

    def text(self, args: tuple[Any, ...]) -> str:
        shown = tuple(getattr(a, "name", a) for a in args)
        try:
            return python_format(self.format).format(*shown)
        except (ValueError, IndexError, TypeError):
            return self.format + " " + " ".join(str(a) for a in shown)


def event(
    severity: Severity,
    format: str,
    *,
    id: int | None = None,
    throttle: int | None = None,
    every: float | None = None,
) -> Callable[[F], F]:
    """Declare the decorated stub an event; calling it on an instance emits the event."""
    if throttle is not None and throttle < 1:
        raise ValueError(f"throttle must be at least 1, not {throttle}")

    def decorate(func: F) -> F:
        func.__fprimepy_event__ = dict(  # type: ignore[attr-defined]
            severity=Severity(severity),
            format=format,
            id=id,
            throttle=throttle,
            every=every,
            description=(func.__doc__ or "").strip().split("\n\n")[0],
        )
        return func

    return decorate
