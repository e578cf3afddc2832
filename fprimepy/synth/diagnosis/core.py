"""The smallest set of the user's sentences that still fails: deletion-based minimal core.

Start from every candidate conjunct; try deleting each in turn and keep the deletion when the rest
still fails in the same way (the solver is the oracle). The result is minimal: deleting any one
more conjunct makes the failure go away (for the monotone failures here, a minimal unsatisfiable
or unrealizable subset; Könighofer et al. 2013, Sec. 4). Generated constraints (topology, region
encoding) are never candidates: they stay in every sub-specification.
"""

from __future__ import annotations

from fprimepy.synth.diagnosis.analysis import Cause
from fprimepy.synth.diagnosis.selection import Item, Selection

__all__ = ("minimal_core",)


def minimal_core(sel: Selection, cause: Cause) -> tuple[Item, ...]:
    """A minimal subset of ``cause.candidates`` (never generated constraints) that still fails."""
    core = [item for item in cause.candidates if not item.fixed]
    for item in list(core):
        trial = [other for other in core if other is not item]
        if cause.still_fails(sel, trial):
            core = trial
    return tuple(core)
