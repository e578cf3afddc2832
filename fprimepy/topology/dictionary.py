"""The ground dictionary: every command, event, channel and parameter of a deployment with its
absolute id, and F Prime's JSON dictionary format (``fpp-to-dict``, spec ``fpp-json-dict.md``).

:func:`Dictionary.from_topology` numbers everything as the runtime does (instance base id +
relative id) and names it ``instance.NAME``, so fprime-gds shows the names the console shows;
:func:`Dictionary.from_json` reads a dictionary back (so a console can attach to a deployment with
only its dictionary file), rebuilding enum types as :class:`enum.IntEnum` classes.
"""

from __future__ import annotations

import builtins
import difflib
import enum
import json
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fprimepy.core.fw import CmdResponse, PacketType, Severity
from fprimepy.core.types import (
    F32,
    F64,
    I8,
    I16,
    I32,
    I64,
    U8,
    U16,
    U32,
    U64,
    String,
    base_type,
    fw_type_of,
    qualified_type_name,
)
from fprimepy.errors import InputError, Location, brief
from fprimepy.reading import read_json
from fprimepy.topology.build import load_topology
from fprimepy.version import VERSION

__all__ = (
    "Arg",
    "ChannelDef",
    "CommandDef",
    "Dictionary",
    "EventDef",
    "ParamDef",
    "load_dictionary",
)

FRAMEWORK_VERSION = "4.1.0"
DICTIONARY_SPEC_VERSION = "1.0.0"

_PRIMITIVES: dict[str, Any] = {
    "U8": U8,
    "U16": U16,
    "U32": U32,
    "U64": U64,
    "I8": I8,
    "I16": I16,
    "I32": I32,
    "I64": I64,
    "F32": F32,
    "F64": F64,
    "bool": bool,
}
_FW_ENUMS: dict[type, str] = {CmdResponse: "Fw.CmdResponse", Severity: "Fw.LogSeverity"}


@dataclass(frozen=True)
class Arg:
    """An argument of a command or event: its name and F Prime type (an annotation)."""

    name: str
    type: Any

    @property
    def enum(self) -> builtins.type[enum.IntEnum] | None:  # the field `type` hides the builtin here
        py = base_type(self.type)
        return py if isinstance(py, type) and issubclass(py, enum.IntEnum) else None

    @property
    def type_name(self) -> str:
        t = fw_type_of(self.type)
        return f"string size {t.size}" if t.is_string else t.name


@dataclass(frozen=True)
class CommandDef:
    name: str
    opcode: int
    args: tuple[Arg, ...] = ()
    kind: str = "sync"
    description: str = ""

    @property
    def signature(self) -> str:
        return f"{self.name}(" + ", ".join(f"{a.name}: {a.type_name}" for a in self.args) + ")"


class _Qualified:
    """A dictionary entry named ``instance.NAME``."""

    name: str

    @property
    def instance(self) -> str:
        return self.name.rsplit(".", 1)[0]

    @property
    def short_name(self) -> str:
        return self.name.rsplit(".", 1)[1]


@dataclass(frozen=True)
class EventDef(_Qualified):
    name: str
    id: int
    severity: Severity
    format: str
    args: tuple[Arg, ...] = ()
    description: str = ""
    throttle: int | None = None


@dataclass(frozen=True)
class ChannelDef(_Qualified):
    name: str
    id: int
    type: Any
    update: str = "always"
    format: str | None = None
    description: str = ""


@dataclass(frozen=True)
class ParamDef:
    name: str
    id: int
    type: Any
    default: Any


class Dictionary:
    """The commands, events, channels and parameters of one deployment."""

    def __init__(
        self,
        name: str,
        commands: Iterable[CommandDef],
        events: Iterable[EventDef],
        channels: Iterable[ChannelDef],
        params: Iterable[ParamDef] = (),
        project_version: str = VERSION,
    ) -> None:
        self.name = name
        self.project_version = project_version
        self.commands: dict[str, CommandDef] = {c.name: c for c in commands}
        self.events: dict[str, EventDef] = {e.name: e for e in events}
        self.channels: dict[str, ChannelDef] = {c.name: c for c in channels}
        self.params: dict[str, ParamDef] = {p.name: p for p in params}
        self.opcodes: dict[int, CommandDef] = {c.opcode: c for c in self.commands.values()}
        self.event_ids: dict[int, EventDef] = {e.id: e for e in self.events.values()}
        self.channel_ids: dict[int, ChannelDef] = {c.id: c for c in self.channels.values()}

    def __repr__(self) -> str:
        return (
            f"<Dictionary {self.name}: {len(self.commands)} commands, {len(self.events)} events, "
            f"{len(self.channels)} channels>"
        )

    def command(
        self, name: str, where: Location | None = None, line: str | None = None
    ) -> CommandDef:
        """The command ``instance.MNEMONIC``.

        Raises:
            InputError: for an unknown name, with the closest known name.
        """
        found = self.commands.get(name)
        if found is None:
            close = difflib.get_close_matches(name, list(self.commands), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"unknown command {brief(name)}{hint}", where, source_line=line)
        return found

    # ------------------------------------------------------------------ from a topology
    @classmethod
    def from_topology(cls, topology: Any) -> Dictionary:
        """The dictionary of a :class:`~fprimepy.topology.Topology` (ids = base id + relative id)."""
        commands: list[CommandDef] = []
        events: list[EventDef] = []
        channels: list[ChannelDef] = []
        params: list[ParamDef] = []
        for instance, ispec in topology.spec.instances.items():
            model = topology.model(instance)
            base = ispec.base_id
            for c in model.commands.values():
                commands.append(
                    CommandDef(
                        f"{instance}.{c.mnemonic}",
                        base + (c.opcode or 0),
                        tuple(Arg(n, a) for n, a in c.arguments),
                        c.implicit or c.kind,
                        c.description,
                    )
                )
            for e in model.events.values():
                events.append(
                    EventDef(
                        f"{instance}.{e.name}",
                        base + (e.id or 0),
                        e.severity,
                        e.format,
                        tuple(Arg(n, a) for n, a in e.arguments),
                        e.description,
                        e.throttle,
                    )
                )
            for t in model.channels.values():
                update = "on change" if t.update == "on_change" else "always"
                channels.append(
                    ChannelDef(
                        f"{instance}.{t.name}",
                        base + (t.id or 0),
                        t.type,
                        update,
                        t.format,
                        t.description,
                    )
                )
            for p in model.params.values():
                params.append(
                    ParamDef(f"{instance}.{p.name}", base + (p.id or 0), p.type, p.default)
                )
        return cls(topology.name, commands, events, channels, params)

    # ------------------------------------------------------------------ JSON
    def enum_name(self, cls_: type[enum.IntEnum]) -> str:
        return (
            _FW_ENUMS.get(cls_)
            or getattr(cls_, "__fprimepy_qualified__", None)
            or qualified_type_name(cls_)  # as the FPP export names it
        )

    def _type_json(self, annotation: Any, enums: dict[str, type[enum.IntEnum]]) -> dict[str, Any]:
        py = base_type(annotation)
        if isinstance(py, type) and issubclass(py, enum.IntEnum):
            qualified = self.enum_name(py)
            enums[qualified] = py
            return {"name": qualified, "kind": "qualifiedIdentifier"}
        return _primitive_json(fw_type_of(annotation).name, fw_type_of(annotation).size)

    def to_json(self) -> dict[str, Any]:
        """The dictionary in F Prime's JSON format (what ``fpp-to-dict`` writes)."""
        enums: dict[str, type[enum.IntEnum]] = {}
        commands = [
            {
                "name": c.name,
                "commandKind": c.kind,
                "opcode": c.opcode,
                "formalParams": [
                    {"name": a.name, "type": self._type_json(a.type, enums), "ref": False}
                    for a in c.args
                ],
                **({"annotation": c.description} if c.description else {}),
            }
            for c in sorted(self.commands.values(), key=lambda c: c.opcode)
        ]
        events = [
            {
                "name": e.name,
                "severity": e.severity.name,
                "formalParams": [
                    {"name": a.name, "type": self._type_json(a.type, enums), "ref": False}
                    for a in e.args
                ],
                "id": e.id,
                "format": e.format,
                **({"annotation": e.description} if e.description else {}),
                **({"throttle": {"count": e.throttle, "every": None}} if e.throttle else {}),
            }
            for e in sorted(self.events.values(), key=lambda e: e.id)
        ]
        channels = [
            {
                "name": c.name,
                "type": self._type_json(c.type, enums),
                "id": c.id,
                "telemetryUpdate": c.update,
                **({"format": c.format} if c.format else {}),
                **({"annotation": c.description} if c.description else {}),
            }
            for c in sorted(self.channels.values(), key=lambda c: c.id)
        ]
        params = [
            {
                "name": p.name,
                "type": self._type_json(p.type, enums),
                "id": p.id,
                "default": _json_value(p.default, self),
            }
            for p in sorted(self.params.values(), key=lambda p: p.id)
        ]
        types = [_enum_json(name, e) for name, e in sorted(enums.items())]
        types += _framework_types()
        return {
            "metadata": {
                "deploymentName": self.name,
                "projectVersion": self.project_version,
                "frameworkVersion": FRAMEWORK_VERSION,
                "libraryVersions": [],
                "dictionarySpecVersion": DICTIONARY_SPEC_VERSION,
            },
            "typeDefinitions": types,
            "constants": _framework_constants(),
            "commands": commands,
            "parameters": params,
            "events": events,
            "telemetryChannels": channels,
            "records": [],
            "containers": [],
            "telemetryPacketSets": [],
        }

    def to_json_text(self) -> str:
        """The JSON dictionary as ``fprimepy dict`` writes it (and a server sends it)."""
        return json.dumps(self.to_json(), indent=2) + "\n"

    def write(self, path: Path | str) -> None:
        """Write the JSON dictionary (atomically: a temporary file, then rename)."""
        target = Path(path)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.tmp")
        tmp.write_text(self.to_json_text(), encoding="utf-8")
        tmp.replace(target)

    @classmethod
    def from_json(cls, data: dict[str, Any], source: str = "<dictionary>") -> Dictionary:
        """Read a JSON dictionary (ours or ``fpp-to-dict``'s: primitives, strings, enums, aliases).

        Raises:
            InputError: for a malformed dictionary or an unsupported type.
        """
        try:
            defs = {t["qualifiedName"]: t for t in data.get("typeDefinitions", [])}
            cache: dict[str, Any] = {}

            def typ(t: dict[str, Any]) -> Any:
                return _annotation_of(t, defs, cache, source)

            def args(entry: dict[str, Any]) -> tuple[Arg, ...]:
                return tuple(Arg(p["name"], typ(p["type"])) for p in entry.get("formalParams", []))

            commands = [
                CommandDef(
                    c["name"],
                    c["opcode"],
                    args(c),
                    c.get("commandKind", "sync"),
                    c.get("annotation", ""),
                )
                for c in data["commands"]
            ]
            events = [
                EventDef(
                    e["name"],
                    e["id"],
                    Severity[e["severity"]],
                    e.get("format", ""),
                    args(e),
                    e.get("annotation", ""),
                    (e.get("throttle") or {}).get("count"),
                )
                for e in data["events"]
            ]
            channels = [
                ChannelDef(
                    c["name"],
                    c["id"],
                    typ(c["type"]),
                    c.get("telemetryUpdate", "always"),
                    c.get("format"),
                    c.get("annotation", ""),
                )
                for c in data["telemetryChannels"]
            ]
            params = [
                ParamDef(p["name"], p["id"], typ(p["type"]), p.get("default"))
                for p in data.get("parameters", [])
            ]
            meta = data.get("metadata", {})
            return cls(
                meta.get("deploymentName", "Deployment"),
                commands,
                events,
                channels,
                params,
                meta.get("projectVersion", VERSION),
            )
        except (KeyError, TypeError, AttributeError) as exc:
            raise InputError(
                f"malformed dictionary: missing or bad field {exc}", Location(source)
            ) from None


def _primitive_json(name: str, size: int) -> dict[str, Any]:
    if name == "string":
        return {"name": "string", "kind": "string", "size": size}
    if name == "bool":
        return {"name": "bool", "kind": "bool", "size": 8}
    if name.startswith("F"):
        return {"name": name, "kind": "float", "size": int(name[1:])}
    return {"name": name, "kind": "integer", "size": int(name[1:]), "signed": name.startswith("I")}


def _enum_json(name: str, cls_: type[enum.IntEnum]) -> dict[str, Any]:
    members = list(cls_)
    return {
        "kind": "enum",
        "qualifiedName": name,
        "representationType": _primitive_json("I32", 32),
        "enumeratedConstants": [{"name": m.name, "value": int(m)} for m in members],
        "default": f"{name}.{members[0].name}" if members else None,
    }


def _alias(name: str, prim: str) -> dict[str, Any]:
    t = _primitive_json(prim, 0)
    return {"kind": "alias", "qualifiedName": name, "type": t, "underlyingType": t}


def _framework_types() -> list[dict[str, Any]]:
    """F Prime v4's configured framework types (``default/config/FpConfig.fpp``, ``ComCfg.fpp``)."""
    u16 = _primitive_json("U16", 16)
    apid = {
        "kind": "enum",
        "qualifiedName": "ComCfg.Apid",
        "representationType": u16,
        "enumeratedConstants": [{"name": p.name, "value": int(p)} for p in PacketType],
        "default": "ComCfg.Apid.FW_PACKET_UNKNOWN",
    }
    time_base = {
        "kind": "enum",
        "qualifiedName": "TimeBase",
        "representationType": u16,
        "enumeratedConstants": [
            {"name": "TB_NONE", "value": 0},
            {"name": "TB_PROC_TIME", "value": 1},
            {"name": "TB_WORKSTATION_TIME", "value": 2},
            {"name": "TB_SC_TIME", "value": 3},
            {"name": "TB_FPGA_TIME", "value": 4},
            {"name": "TB_DONT_CARE", "value": 0xFFFF},
        ],
        "default": "TimeBase.TB_NONE",
    }
    aliases = [
        _alias("FwPacketDescriptorType", "U16"),
        _alias("FwOpcodeType", "U32"),
        _alias("FwChanIdType", "U32"),
        _alias("FwEventIdType", "U32"),
        _alias("FwPrmIdType", "U32"),
        _alias("FwSizeStoreType", "U16"),
        _alias("FwTimeBaseStoreType", "U16"),
        _alias("FwTimeContextStoreType", "U8"),
        _alias("FwTlmPacketizeIdType", "U16"),
    ]
    return [apid, time_base, *aliases]


def _framework_constants() -> list[dict[str, Any]]:
    def const(name: str, prim: str, value: int) -> dict[str, Any]:
        return {
            "kind": "constant",
            "qualifiedName": name,
            "type": _primitive_json(prim, 0),
            "value": value,
        }

    return [
        const("FW_FIXED_LENGTH_STRING_SIZE", "U32", 256),
        const("ComCfg.SpacecraftId", "U32", 0x44),
        const("ComCfg.TmFrameFixedSize", "U32", 1024),
    ]


def _json_value(value: Any, dictionary: Dictionary) -> Any:
    if isinstance(value, enum.IntEnum):
        return f"{dictionary.enum_name(type(value))}.{value.name}"
    return value


def _annotation_of(
    t: dict[str, Any], defs: dict[str, Any], cache: dict[str, Any], source: str
) -> Any:
    name = t["name"]
    if name in _PRIMITIVES:
        return _PRIMITIVES[name]
    if name == "string" or t.get("kind") == "string":
        return String[int(t.get("size", 80))]
    if name in cache:
        return cache[name]
    d = defs.get(name)
    if d is None:
        raise InputError(f"dictionary type {name!r} is not defined", Location(source))
    if d["kind"] == "alias":
        cache[name] = _annotation_of(d["underlyingType"], defs, cache, source)
    elif d["kind"] == "enum":
        members = {c["name"]: c["value"] for c in d["enumeratedConstants"]}
        made = enum.IntEnum(name.rsplit(".", 1)[-1], members)  # type: ignore[misc]
        made.__fprimepy_qualified__ = name  # type: ignore[attr-defined]
        cache[name] = made
    else:
        raise InputError(
            f"dictionary type {name!r} of kind {d['kind']!r} is not supported", Location(source)
        )
    return cache[name]


def load_dictionary(path: Path | str) -> Dictionary:
    """A dictionary from a JSON dictionary file, or from a topology YAML file.

    Raises:
        InputError: if the file cannot be read or is not a dictionary or a topology.
    """
    p = Path(path)
    if p.suffix in (".yaml", ".yml"):
        return Dictionary.from_topology(load_topology(p))
    data = read_json(p, what="dictionary")
    if not isinstance(data, dict):
        raise InputError("a dictionary must be a JSON object", Location(str(p), 1, 1))
    return Dictionary.from_json(data, str(p))
