"""The ground system: F Prime's ground protocol (framing, packets, JSON dictionary), the ground
link of a deployment, the interactive console, command sequences and run logs."""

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
