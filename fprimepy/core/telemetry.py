"""Telemetry channels: ``Count = telemetry(U32, update="on_change")``; ``self.Count.write(5)``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, overload

if TYPE_CHECKING:
    from fprimepy.core.component import Component

__all__ = ("Channel", "TelemetrySpec", "telemetry")

Update = Literal["always", "on_change"]


@dataclass(frozen=True)
class TelemetrySpec:
    """A telemetry channel declared on a component class. ``id`` is relative to the base id."""

    type: Any
    id: int | None = None
    update: Update = "always"
    format: str | None = None
    description: str = ""
    name: str = field(default="")

    def __set_name__(self, owner: type, name: str) -> None:
        object.__setattr__(self, "name", name)

    @overload
    def __get__(self, instance: None, owner: type) -> TelemetrySpec: ...
    @overload
    def __get__(self, instance: object, owner: type) -> Channel: ...
    def __get__(self, instance: object | None, owner: type) -> TelemetrySpec | Channel:
        if instance is None:
            return self
        raise AttributeError(f"channel {self.name} is bound when the component is created")


def telemetry(
    type: Any,
    *,
    id: int | None = None,
    update: Update = "always",
    format: str | None = None,
    description: str = "",
) -> TelemetrySpec:
    """Declare a telemetry channel of F Prime type ``type``."""
    if update not in ("always", "on_change"):
        raise ValueError(f"update must be 'always' or 'on_change', not {update!r}")
    return TelemetrySpec(type, id, update, format, description)


class Channel:
    """A channel bound to a component instance."""

    __slots__ = ("_first", "_write", "component", "id", "last", "spec")

    def __init__(self, component: Component, spec: TelemetrySpec, absolute_id: int) -> None:
        self.component = component
        self.spec = spec
        self.id = absolute_id
        self.last: Any = None
        self._first = True
        self._write = component._emit_telemetry

    def write(self, value: Any) -> None:
        """Send ``value`` (with ``update="on_change"``: only if it differs from the last one sent)."""
        if self.spec.update == "on_change" and not self._first and value == self.last:
            return
        self._first = False
        self.last = value
        self._write(self, value)
