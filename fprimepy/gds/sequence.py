"""Plain-text command sequences, under their ground-system name.

Their home is :mod:`fprimepy.topology.sequence` (the runtime level: the on-board sequencer runs
them too, and must not import the ground system); this module re-exports it.
"""

from __future__ import annotations

from fprimepy.topology.sequence import (
    Sequence,
    SequenceResult,
    Step,
    load_sequence,
    parse_sequence,
    run_sequence,
)

__all__ = ("Sequence", "SequenceResult", "Step", "load_sequence", "parse_sequence", "run_sequence")
