"""The strategy automaton of a robot as pictures: Graphviz DOT text and a PNG drawn here."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

from fprimepy.logic import Automaton

__all__ = ("write_strategy_pictures",)


def write_strategy_pictures(
    aut: Automaton,
    folder: str | os.PathLike[str],
    title: str,
    region_points: Mapping[str, tuple[float, float]] | None = None,
    *,
    places: Callable[[str], str] | None = None,
    goals: Sequence[str] = (),
) -> tuple[Path, Path]:
    """Write ``<title>-strategy.dot`` and ``<title>-strategy.png`` into ``folder``; return both.

    ``region_points`` (piece -> its point on the map) places each state near its region;
    ``places`` (piece -> the region's name) labels the regions; ``goals`` (the sentence of each
    goal, by the strategy's rank) labels the goals.
    """
    from fprimepy.formats import to_dot
    from fprimepy.sim.render import render_strategy

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    dot = out / f"{title}-strategy.dot"
    tmp = dot.with_name(f".{dot.name}.tmp")
    tmp.write_text(to_dot(aut, name=title, places=places, goals=goals), encoding="utf-8")
    tmp.replace(dot)
    points = dict(region_points) if region_points is not None else None
    png = render_strategy(
        aut,
        out / f"{title}-strategy.png",
        title=f"{title} strategy",
        region_points=points,
        places=places,
        goals=goals,
    )
    return dot, png
