"""The ground system: F Prime's ground protocol (framing, packets, JSON dictionary), the ground
link of a deployment, the interactive console, command sequences and run logs.

Names are imported on first use, so that ``fprimepy --help`` (whose ``run`` verb takes the ground
options) stays fast.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from fprimepy.gds.address import parse_address
    from fprimepy.gds.codec import convert_argument, convert_values, encode_args, split_arguments
    from fprimepy.gds.dictionary import (
        Arg,
        ChannelDef,
        CommandDef,
        Dictionary,
        EventDef,
        ParamDef,
        load_dictionary,
    )
    from fprimepy.gds.framing import CcsdsFraming, FprimeFraming, Framing, make_framing
    from fprimepy.gds.ground import Ground, LocalGround, RemoteGround
    from fprimepy.gds.link import GroundLink
    from fprimepy.gds.packets import PacketType, decode_packet, encode_command
    from fprimepy.gds.runlog import EventFilter, RunLog
    from fprimepy.gds.sequence import (
        Sequence,
        SequenceResult,
        Step,
        load_sequence,
        parse_sequence,
        run_sequence,
    )

_WHERE = {
    "parse_address": "address",
    "convert_argument": "codec",
    "convert_values": "codec",
    "encode_args": "codec",
    "split_arguments": "codec",
    "Arg": "dictionary",
    "ChannelDef": "dictionary",
    "CommandDef": "dictionary",
    "Dictionary": "dictionary",
    "EventDef": "dictionary",
    "ParamDef": "dictionary",
    "load_dictionary": "dictionary",
    "CcsdsFraming": "framing",
    "FprimeFraming": "framing",
    "Framing": "framing",
    "make_framing": "framing",
    "Ground": "ground",
    "LocalGround": "ground",
    "RemoteGround": "ground",
    "GroundLink": "link",
    "PacketType": "packets",
    "decode_packet": "packets",
    "encode_command": "packets",
    "EventFilter": "runlog",
    "RunLog": "runlog",
    "Sequence": "sequence",
    "SequenceResult": "sequence",
    "Step": "sequence",
    "load_sequence": "sequence",
    "parse_sequence": "sequence",
    "run_sequence": "sequence",
}

__all__ = (
    "Arg",
    "CcsdsFraming",
    "ChannelDef",
    "CommandDef",
    "Dictionary",
    "EventDef",
    "EventFilter",
    "FprimeFraming",
    "Framing",
    "Ground",
    "GroundLink",
    "LocalGround",
    "PacketType",
    "ParamDef",
    "RemoteGround",
    "RunLog",
    "Sequence",
    "SequenceResult",
    "Step",
    "convert_argument",
    "convert_values",
    "decode_packet",
    "encode_args",
    "encode_command",
    "load_dictionary",
    "load_sequence",
    "make_framing",
    "parse_address",
    "parse_sequence",
    "run_sequence",
    "split_arguments",
)


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'fprimepy.gds' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"fprimepy.gds.{module}"), name)
    globals()[name] = value
    return value
