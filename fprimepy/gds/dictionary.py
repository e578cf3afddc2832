"""The ground dictionary, under its ground-system name.

Its home is :mod:`fprimepy.topology.dictionary` (the runtime level: on-board components such as the
sequencer read it too, and must not import the ground system); this module re-exports it.
"""

from __future__ import annotations

from fprimepy.topology.dictionary import (
    Arg,
    ChannelDef,
    CommandDef,
    Dictionary,
    EventDef,
    ParamDef,
    load_dictionary,
)

__all__ = (
    "Arg",
    "ChannelDef",
    "CommandDef",
    "Dictionary",
    "EventDef",
    "ParamDef",
    "load_dictionary",
)
