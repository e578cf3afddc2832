"""The topology file's schema (pydantic), with errors that name the file and line.

::

    topology: Ref
    instances:
      cmdDisp:   {class: fprimepy.components.svc.CommandDispatcher, base_id: 0x100, queue_size: 32}
      blinker:   {class: fprimepy.components.demo.Blinker, base_id: 0x200, init: {period: 0.5}}
    connections:
      - rateGroupDriver.cycleOut[0] -> rateGroup1.CycleIn
    patterns:
      command: cmdDisp
      event: eventLogger
      telemetry: tlmStore
      param: prmDb
      time: timeSource
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Literal

import pydantic
from pydantic import BaseModel, ConfigDict, Field

from fprimepy.errors import InputError, Location, brief
from fprimepy.topology.yamlsource import load_yaml, location_of

__all__ = ("ConnectionSpec", "InstanceSpec", "PatternSpec", "TopologySpec", "load_topology_spec")

PATTERN_KINDS = ("command", "event", "telemetry", "param", "time")

_ENDPOINT = r"([A-Za-z_]\w*)\.([A-Za-z_]\w*)(?:\[(\d{1,9})\])?"  # a port index is an I32
_CONNECTION = re.compile(rf"^\s*{_ENDPOINT}\s*->\s*{_ENDPOINT}\s*$")


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class InstanceSpec(_Model):
    class_: str = Field(alias="class", description="dotted path of the component class")
    base_id: int = Field(0, ge=0, le=0xFFFF_FFFF)  # F Prime's ids are U32
    queue_size: int = Field(16, ge=1)
    priority: int = 0
    init: dict[str, Any] = Field(default_factory=dict)
    node: str | None = None


class ConnectionSpec(_Model):
    source: str
    source_port: str
    source_index: int
    target: str
    target_port: str
    target_index: int
    line: int | None = None

    def __str__(self) -> str:
        return (
            f"{self.source}.{self.source_port}[{self.source_index}] -> "
            f"{self.target}.{self.target_port}[{self.target_index}]"
        )


class PatternSpec(_Model):
    command: str | None = None
    event: str | None = None
    telemetry: str | None = None
    param: str | None = None
    time: str | None = None


class TopologySpec(_Model):
    topology: str = "Deployment"
    clock: Literal["real", "virtual"] = "real"
    fault_policy: Literal["event", "fatal"] = "event"
    instances: dict[str, InstanceSpec]
    connections: list[str] = Field(default_factory=list)
    patterns: PatternSpec = Field(default_factory=PatternSpec)
    source: str = "<topology>"
    lines: dict[str, int] = Field(default_factory=dict, exclude=True)

    def parsed_connections(self, raw: Any = None) -> list[ConnectionSpec]:
        """The direct connections, parsed from their ``a.p[i] -> b.q[j]`` text."""
        result = []
        for i, text in enumerate(self.connections):
            where = location_of(self.source, raw, ("connections", i)) if raw is not None else None
            m = _CONNECTION.match(text)
            if m is None:
                raise InputError(
                    f"connection {brief(text, 80)} is not of the form "
                    "'source.port[index] -> target.port[index]'",
                    where or Location(self.source),
                )
            src, sport, sidx, dst, dport, didx = m.groups()
            result.append(
                ConnectionSpec(
                    source=src,
                    source_port=sport,
                    source_index=int(sidx or 0),
                    target=dst,
                    target_port=dport,
                    target_index=int(didx or 0),
                    line=where.line if where else None,
                )
            )
        return result


def load_topology_spec(path: Path | str) -> tuple[TopologySpec, list[ConnectionSpec], Any]:
    """Read and validate a topology file; returns the spec, its parsed connections and the raw data."""
    source = str(path)
    raw = load_yaml(path)
    if not isinstance(raw, dict):
        raise InputError(
            "a topology file must be a mapping with 'instances'", Location(source, 1, 1)
        )
    try:
        spec = TopologySpec.model_validate({**raw, "source": source})
    except pydantic.ValidationError as exc:
        error = exc.errors()[0]
        loc = tuple(p for p in error["loc"])
        where = location_of(source, raw, loc)
        field = ".".join(str(p) for p in loc) or "topology"
        message = error["msg"]
        if error["type"] == "extra_forbidden":
            message = f"unknown key {loc[-1]!r}"
        elif error["type"] == "missing":
            message = f"missing key {loc[-1]!r}"
        elif loc[-1:] == ("base_id",) and error["type"] == "less_than_equal":
            message = "at most 0xffffffff: F Prime's ids are U32"
        raise InputError(f"{field}: {message}", where) from None
    return spec, spec.parsed_connections(raw), raw
