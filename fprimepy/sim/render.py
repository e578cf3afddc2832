"""Pictures of a simulation: the trajectory plot, the animated GIF, the photos, the strategy.

Everything draws with matplotlib's Agg canvas (no display needed) and writes its file atomically.

* :func:`render_trajectories`: every robot's path on the decomposed map, with the run's events
  marked where they happened (sensor changes, actions, photos, signals between robots).
* :func:`render_animation`: the run as an animated GIF (Agg frames, blitted; pillow writes the
  GIF), one frame per ``frame_step`` seconds of simulated time, with a progress bar on a
  terminal when it takes more than a second (:mod:`fprimepy.sim.progress`).
* :func:`render_photo`: the scene around a robot, as its camera would see it (``take_photo``).
* :func:`render_strategy`: the strategy automaton as a picture (states, transitions, goals),
  laid out with networkx.
"""

from __future__ import annotations

import bisect
import itertools
import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from fprimepy.files import atomic_path
from fprimepy.logic import Automaton, PlaceNames
from fprimepy.maps import Decomposition
from fprimepy.maps.render import polygon_patch, rgb_of
from fprimepy.sim.progress import RenderProgress
from fprimepy.sim.vehicles import Sample, Vehicle
from fprimepy.sim.world import World

__all__ = (
    "GOAL_LABEL_WIDTH",
    "MARK_STYLES",
    "draw_map",
    "goal_label",
    "render_animation",
    "render_photo",
    "render_strategy",
    "render_trajectories",
    "sample_at",
    "strategy_caption",
    "strategy_counts",
)

#: how each kind of mark is drawn: (marker, colour, legend text)
MARK_STYLES: dict[str, tuple[str, str, str]] = {
    "start": ("^", "black", "take-off / start finished"),
    "env": ("*", "crimson", "sensor changed"),
    "action": ("D", "darkorange", "action started"),
    "done": ("P", "forestgreen", "action finished"),
    "photo": ("s", "deeppink", "photo taken"),
    "signal": ("o", "purple", "signal to another robot"),
    "work": ("X", "saddlebrown", "work at the target"),
    "stopped": ("v", "dimgray", "action stopped"),
}
_ROBOT_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf")
_LABELLED = ("env", "action", "photo", "signal", "work", "stopped")


def _save(figure: Figure, path: Path, fmt: str = "png") -> Path:
    with atomic_path(path) as temporary:
        figure.savefig(temporary, format=fmt)
    return path


def _avoided(world: World) -> set[str]:
    return {a for v in world.vehicles.values() for a in v.avoid}


def draw_map(
    ax: Axes, decomposition: Decomposition, *, avoided: set[str], labels: bool = True
) -> None:
    """The pieces, tinted by their regions; avoided regions hatched red; obstacles grey."""
    region_map = decomposition.region_map
    colours = {r.name: rgb_of(r.color) for r in region_map.regions}
    ax.set_aspect("equal")
    if region_map.boundary is not None:
        ax.add_patch(
            polygon_patch(region_map.boundary.polygon, facecolor="white", edgecolor="black", lw=1.5)
        )
    for piece in decomposition.pieces:
        names = [
            n for n in region_map.ordered(piece.regions) if n not in avoided
        ] or region_map.ordered(piece.regions)
        if names:
            mean = tuple(sum(colours[n][k] for n in names) / len(names) for k in range(3))
            face: tuple[float, ...] = (*mean, 0.22)
        else:
            face = (0.93, 0.93, 0.93, 1.0)
        ax.add_patch(polygon_patch(piece.polygon, facecolor=face, edgecolor="0.55", lw=0.6))
    for region in region_map.regions:
        if region.name in avoided:
            ax.add_patch(
                polygon_patch(
                    region.polygon,
                    facecolor=(0.8, 0.1, 0.1, 0.10),
                    edgecolor="crimson",
                    hatch="//",
                    lw=1.4,
                )
            )
        elif region.obstacle:
            ax.add_patch(
                polygon_patch(
                    region.polygon,
                    facecolor=(0.35, 0.35, 0.35, 0.6),
                    edgecolor="black",
                    hatch="xx",
                    lw=1.0,
                )
            )
    if labels:
        for piece in decomposition.pieces:
            names = region_map.ordered(piece.regions)
            ax.annotate(
                f"{piece.name}\n{','.join(names)}" if names else piece.name,
                piece.point,
                ha="center",
                va="center",
                fontsize=7,
                color="0.35",
                parse_math=False,
                zorder=2,
            )
        for region in region_map.regions:
            if region.name in avoided or region.obstacle:
                c = region.polygon.centroid
                ax.annotate(
                    region.name.upper(),
                    (c.x, c.y),
                    ha="center",
                    va="center",
                    fontsize=10,
                    color="crimson" if region.name in avoided else "black",
                    fontweight="bold",
                    alpha=0.5,
                    parse_math=False,
                    zorder=2,
                )
    minx, miny, maxx, maxy = (
        region_map.boundary.polygon
        if region_map.boundary is not None
        else decomposition.pieces[0].polygon
    ).bounds
    if region_map.boundary is None:
        for p in decomposition.pieces:
            bx = p.polygon.bounds
            minx, miny, maxx, maxy = (
                min(minx, bx[0]),
                min(miny, bx[1]),
                max(maxx, bx[2]),
                max(maxy, bx[3]),
            )
    pad = 0.02 * max(maxx - minx, maxy - miny)
    ax.set_xlim(minx - pad, maxx + pad)
    ax.set_ylim(miny - pad, maxy + pad)
    ax.tick_params(labelsize=7)


def _colours(world: World) -> dict[str, str]:
    return {name: _ROBOT_COLOURS[i % len(_ROBOT_COLOURS)] for i, name in enumerate(world.vehicles)}


def render_trajectories(world: World, path: str | os.PathLike[str], *, title: str = "") -> Path:
    """Every robot's path on the map, with the events of the run marked where they happened."""
    from matplotlib.lines import Line2D

    region_map = world.decomposition.region_map
    minx, miny, maxx, maxy = _bounds(world.decomposition)
    aspect = (maxy - miny) / max(maxx - minx, 1e-9)
    figure = Figure(figsize=(13.0, max(5.0, 8.6 * aspect + 1.0)), dpi=110)
    ax = figure.add_axes((0.04, 0.07, 0.62, 0.86))
    draw_map(ax, world.decomposition, avoided=_avoided(world))
    ax.set_xlabel(region_map.units, fontsize=8)
    colours = _colours(world)
    handles: list[Any] = []
    for name, vehicle in world.vehicles.items():
        if not vehicle.samples:
            continue
        xs = [s.x for s in vehicle.samples]
        ys = [s.y for s in vehicle.samples]
        colour = colours[name]
        ax.plot(xs, ys, color=colour, lw=2.0, alpha=0.85, zorder=4)
        _arrows(ax, vehicle.samples, colour)
        ax.plot(xs[0], ys[0], marker="o", ms=15, mfc="white", mec=colour, mew=2.5, zorder=6)
        ax.plot(xs[-1], ys[-1], marker="o", ms=10, color=colour, zorder=6)
        handles.append(
            Line2D([], [], color=colour, lw=2.5, label=f"{name} ({vehicle.kind}; ○ start, ● end)")
        )
    used: list[str] = []
    notes: list[str] = []
    for mark in sorted(world.marks, key=lambda m: m.t):
        marker, colour, _ = MARK_STYLES.get(mark.kind, ("o", "gray", mark.kind))
        ax.plot(
            mark.x,
            mark.y,
            marker=marker,
            ms=8,
            color=colour,
            mec="black",
            mew=0.6,
            zorder=7,
            ls="none",
        )
        if mark.kind not in used:
            used.append(mark.kind)
        if mark.kind in _LABELLED:
            number = len(notes) + 1
            angle = 2 * math.pi * (number % 8) / 8
            ax.annotate(
                str(number),
                (mark.x, mark.y),
                xytext=(12 * math.cos(angle), 12 * math.sin(angle)),
                textcoords="offset points",
                fontsize=7,
                fontweight="bold",
                ha="center",
                va="center",
                color=colour,
                zorder=8,
                parse_math=False,
                bbox={"boxstyle": "circle,pad=0.15", "fc": "white", "ec": colour, "lw": 0.8},
            )
            notes.append(f"{number:>2}. t={mark.t:5.1f}s {mark.vehicle}: {mark.label}")
    for kind in used:
        marker, colour, text = MARK_STYLES.get(kind, ("o", "gray", kind))
        handles.append(
            Line2D(
                [],
                [],
                marker=marker,
                color=colour,
                mec="black",
                mew=0.6,
                ls="none",
                ms=8,
                label=text,
            )
        )
    side = figure.add_axes((0.68, 0.07, 0.31, 0.86))
    side.axis("off")
    side.legend(handles=handles, loc="upper left", fontsize=8, frameon=False)
    aircraft = {n: v for n, v in world.vehicles.items() if v.kind == "quadrotor" and v.samples}
    room = 24 if aircraft else 44  # lines of notes above the altitude panel
    shown = notes[:room] + ([f"... and {len(notes) - room} more"] if len(notes) > room else [])
    side.text(
        0.0,
        0.70,
        "\n".join(shown),
        va="top",
        ha="left",
        fontsize=7.2,
        family="monospace",
        transform=side.transAxes,
        parse_math=False,
    )
    if aircraft:
        _altitudes(figure.add_axes((0.71, 0.09, 0.27, 0.2)), world, aircraft, colours)
    figure.suptitle(title or "trajectories", fontsize=12, x=0.35)
    return _save(figure, Path(path))


def _altitudes(
    ax: Axes, world: World, aircraft: dict[str, Vehicle], colours: dict[str, str]
) -> None:
    """The aircraft's altitude over time, with the sensor changes as vertical lines."""
    for name, vehicle in aircraft.items():
        ax.plot(
            [s.t for s in vehicle.samples],
            [s.z for s in vehicle.samples],
            color=colours[name],
            lw=1.5,
        )
    for mark in world.marks:
        if mark.kind == "env" and mark.vehicle in aircraft:
            ax.axvline(mark.t, color="crimson", lw=0.8, ls=":")
    ax.set_title("altitude (m); dotted: sensor changes", fontsize=8)
    ax.set_xlabel("t (s)", fontsize=7)
    ax.tick_params(labelsize=7)
    ax.set_ylim(bottom=0)


def _arrows(ax: Axes, samples: list[Sample], colour: str) -> None:
    """Small arrows along a path every few seconds, showing the direction of travel."""
    last = -1e9
    for a, b in itertools.pairwise(samples):
        if b.t - last < 6.0 or math.hypot(b.x - a.x, b.y - a.y) < 1e-6:
            continue
        last = b.t
        ax.annotate(
            "",
            xy=(b.x, b.y),
            xytext=(a.x, a.y),
            arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 0, "mutation_scale": 12},
            zorder=5,
        )


def _bounds(decomposition: Decomposition) -> tuple[float, float, float, float]:
    region_map = decomposition.region_map
    if region_map.boundary is not None:
        b = region_map.boundary.polygon.bounds
        return (float(b[0]), float(b[1]), float(b[2]), float(b[3]))
    xs = [c for p in decomposition.pieces for c in (p.polygon.bounds[0], p.polygon.bounds[2])]
    ys = [c for p in decomposition.pieces for c in (p.polygon.bounds[1], p.polygon.bounds[3])]
    return (min(xs), min(ys), max(xs), max(ys))


def sample_at(vehicle: Vehicle, t: float) -> Sample | None:
    """The vehicle's last sample at or before ``t``."""
    times = [s.t for s in vehicle.samples]
    i = bisect.bisect_right(times, t) - 1
    return vehicle.samples[i] if i >= 0 else None


def render_animation(
    world: World,
    path: str | os.PathLike[str],
    *,
    frame_step: float = 1.0,
    fps: int = 8,
    title: str = "",
    dpi: int = 72,
) -> Path:
    """The run as an animated GIF: robots, their recent trails, actions and the sensed values."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    minx, miny, maxx, maxy = _bounds(world.decomposition)
    aspect = (maxy - miny) / max(maxx - minx, 1e-9)
    figure = Figure(figsize=(8.0, 8.0 * aspect + 0.9), dpi=dpi)
    ax = figure.add_axes((0.05, 0.04, 0.92, 0.84))
    draw_map(ax, world.decomposition, avoided=_avoided(world))
    colours = _colours(world)
    scale = max(maxx - minx, maxy - miny)
    trails, dots, texts, rings = {}, {}, {}, {}
    for name in world.vehicles:
        colour = colours[name]
        (trails[name],) = ax.plot([], [], color=colour, lw=2.0, alpha=0.7, zorder=4)
        marker = "^" if world.vehicles[name].kind == "quadrotor" else "s"
        (dots[name],) = ax.plot(
            [], [], marker=marker, ms=13, color=colour, mec="black", zorder=6, ls="none"
        )
        texts[name] = ax.text(
            0,
            0,
            "",
            fontsize=9,
            fontweight="bold",
            color=colour,
            zorder=7,
            parse_math=False,
            bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": colour, "alpha": 0.85},
        )
        rings[name] = Circle(
            (0, 0), 0.05 * scale, fill=False, ec="red", lw=2.5, ls="--", visible=False, zorder=5
        )
        ax.add_patch(rings[name])
    head = figure.text(
        0.5, 0.955, "", ha="center", va="center", fontsize=12, fontweight="bold", parse_math=False
    )
    sub = figure.text(0.5, 0.91, "", ha="center", va="center", fontsize=10, parse_math=False)
    end = world.end
    count = max(1, int(end / frame_step) + 1)
    photos = sorted(world.photos, key=lambda p: p.t)
    places = PlaceNames(world.decomposition.mapping)

    def draw(frame: int) -> None:
        t = min(frame * frame_step, end)
        for name, vehicle in world.vehicles.items():
            here = sample_at(vehicle, t)
            if here is None:
                continue
            recent = [s for s in vehicle.samples if t - 30.0 <= s.t <= t]
            trails[name].set_data([s.x for s in recent], [s.y for s in recent])
            dots[name].set_data([here.x], [here.y])
            height = f" z={here.z:.0f}m" if vehicle.kind == "quadrotor" else ""
            doing = f"\n{', '.join(here.actions)}" if here.actions else ""
            where = places.name(here.piece) if here.piece else ""
            texts[name].set_text(f"{name} {where}{height}{doing}")
            texts[name].set_position((here.x + 0.02 * scale, here.y + 0.02 * scale))
            ring = rings[name]
            ring.set_visible(
                "alarm" in here.actions
                or any(abs(p.t - t) <= frame_step and p.vehicle == name for p in photos)
            )
            ring.set_center((here.x, here.y))
            ring.set_edgecolor("red" if "alarm" in here.actions else "deeppink")
        head.set_text(f"{title}  t = {t:5.1f} s")
        parts = []
        for name in world.vehicles:
            on = [k for k, value in world.sensed(t, name).items() if value]
            parts.append(f"{name} senses {', '.join(on) if on else 'nothing'}")
        sub.set_text(";  ".join(parts))

    # blitting: the map is drawn once; each frame restores it and draws only the moving artists
    moving: list[Any] = [
        *trails.values(),
        *rings.values(),
        *dots.values(),
        *texts.values(),
        head,
        sub,
    ]
    for artist in moving:
        artist.set_animated(True)
    canvas: Any = FigureCanvasAgg(figure)  # backend_agg has no type annotations
    canvas.draw()
    background = canvas.copy_from_bbox(figure.bbox)
    size = canvas.get_width_height()
    frames: list[Any] = []
    palette: Any = None
    with RenderProgress(count, f"drawing {Path(path).name}") as progress:
        for frame in range(count):
            canvas.restore_region(background)
            draw(frame)
            for artist in moving:
                figure.draw_artist(artist)
            rgb = Image.frombuffer(
                "RGBA", size, bytes(canvas.buffer_rgba()), "raw", "RGBA", 0, 1
            ).convert("RGB")
            if palette is None:  # one palette for every frame: the map's, the robots', the rings'
                palette = _palette(
                    rgb, [*colours.values(), "red", "deeppink", "crimson", "black", "white"]
                )
            frames.append(rgb.quantize(palette=palette, dither=Image.Dither.NONE))
            progress.advance()
    target = Path(path)
    with atomic_path(target) as temporary:
        frames[0].save(
            temporary,
            format="GIF",
            save_all=True,
            append_images=frames[1:],
            duration=round(1000 / fps),
            loop=0,
            optimize=False,
        )
    return target


def _palette(first: Any, colours: list[str]) -> Any:
    """A 128-colour palette from the first frame plus swatches of the colours that appear later."""
    from matplotlib.colors import to_rgb
    from PIL import Image

    width, height = first.size
    source = Image.new("RGB", (width, height + 8 * len(colours)))
    source.paste(first, (0, 0))
    for i, name in enumerate(colours):
        rgb = tuple(round(255 * c) for c in to_rgb(name))
        source.paste(rgb, (0, height + 8 * i, width, height + 8 * (i + 1)))
    return source.quantize(colors=128, method=Image.Quantize.MEDIANCUT)


def render_photo(
    world: World, vehicle: str, path: str | os.PathLike[str], *, t: float, radius: float = 80.0
) -> Path:
    """What the robot's camera sees: the map within ``radius`` of it, looking down, and what it senses."""
    v = world.vehicle(vehicle)
    figure = Figure(figsize=(4.0, 4.3), dpi=80)
    ax = figure.add_axes((0.02, 0.02, 0.96, 0.86))
    draw_map(ax, world.decomposition, avoided=_avoided(world), labels=False)
    ax.set_xlim(v.x - radius, v.x + radius)
    ax.set_ylim(v.y - radius, v.y + radius)
    ax.set_xticks([])
    ax.set_yticks([])
    colours = _colours(world)
    for name, other in world.vehicles.items():
        if name != vehicle:
            ax.plot(other.x, other.y, marker="s", ms=12, color=colours[name], mec="black")
    sensed = [k for k, value in world.sensed(t, vehicle).items() if value]
    if sensed:
        ax.plot(v.x, v.y, marker="X", ms=22, color="crimson", mec="black")
        ax.annotate(
            ", ".join(sensed),
            (v.x, v.y),
            xytext=(0, -22),
            textcoords="offset points",
            ha="center",
            fontsize=9,
            color="crimson",
            fontweight="bold",
            parse_math=False,
        )
    ax.add_patch(Circle((v.x, v.y), radius * 0.9, fill=False, ec="black", lw=1, ls=":"))
    ax.plot([v.x - 6, v.x + 6], [v.y, v.y], color="black", lw=1)
    ax.plot([v.x, v.x], [v.y - 6, v.y + 6], color="black", lw=1)
    where = PlaceNames(world.decomposition.mapping).name(v.piece) if v.piece else "?"
    figure.suptitle(
        f"{vehicle} photo, t={t:.1f}s\nat {where}, altitude {v.z:.0f} m",
        fontsize=9,
        y=0.985,
    )
    return _save(figure, Path(path))


def _strategy_layout(
    aut: Automaton, region_points: dict[str, tuple[float, float]] | None
) -> dict[int, tuple[float, float]]:
    """States around the point of their region on the map (a ring per region); else rings by goal."""
    groups: dict[Any, list[int]] = {}
    for sid in sorted(aut.states):
        region = aut.region(sid)
        key: Any = (
            region if region_points and region in region_points else ("goal", aut.states[sid].rank)
        )
        groups.setdefault(key, []).append(sid)
    centres: dict[Any, tuple[float, float]] = {}
    others = [k for k in groups if not (region_points and k in region_points)]
    for k in groups:
        if region_points and k in region_points:
            centres[k] = region_points[k]
    if region_points:
        xs = [p[0] for p in region_points.values()]
        ys = [p[1] for p in region_points.values()]
        span = max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
        for i, k in enumerate(others):
            centres[k] = (max(xs) + span * 0.3, min(ys) + i * span * 0.3)
    else:
        span = 10.0 * max(1, len(groups))
        for i, k in enumerate(others):
            angle = 2 * math.pi * i / max(1, len(others))
            centres[k] = (span * math.cos(angle), span * math.sin(angle))
    points = list(centres.values())
    nearest = min(
        (math.dist(a, b) for i, a in enumerate(points) for b in points[i + 1 :]), default=span
    )
    positions: dict[int, tuple[float, float]] = {}
    for k, members in groups.items():
        cx, cy = centres[k]
        if len(members) == 1:
            positions[members[0]] = (cx, cy)
            continue
        # concentric rings: the inner one holds 8 states, each further one 6 more
        ring, start = 0, 0
        while start < len(members):
            size = min(8 + 6 * ring, len(members) - start)
            radius = nearest * (0.2 + 0.11 * ring)
            for j, sid in enumerate(members[start : start + size]):
                angle = 2 * math.pi * j / size + math.pi / 2 + 0.3 * ring
                positions[sid] = (cx + radius * math.cos(angle), cy + radius * math.sin(angle))
            start += size
            ring += 1
    return positions


def strategy_counts(aut: Automaton) -> tuple[int, int, int]:
    """``(states, transitions, self-loops)``, transitions counted as ``fprimepy verify`` counts
    them: every successor entry of every state, a state's successor ``↺`` itself included."""
    transitions = sum(len(s.successors) for s in aut.states.values())
    loops = sum(1 for sid, s in aut.states.items() for t in s.successors if t == sid)
    return len(aut.states), transitions, loops


def strategy_caption(aut: Automaton, title: str) -> str:
    """The strategy picture's title line: its states and transitions (see :func:`strategy_counts`)."""
    states, transitions, loops = strategy_counts(aut)
    return (
        f"{title}: {states} states, {transitions} transitions, as fprimepy verify counts them "
        f"(every successor of every state; {loops} of them ↺: the state may stay)"
    )


#: a goal's sentence is cut to this many characters in the picture's legend
GOAL_LABEL_WIDTH = 72


def goal_label(rank: int, goals: Sequence[str]) -> str:
    """The legend's text for the states that pursue goal ``rank``: ``goal 0: line 49: Visit
    porch`` (its sentence), or ``goal 0`` when it is not known. A longer text than
    :data:`GOAL_LABEL_WIDTH` loses its middle, so that its start and its end (what is visited,
    ``... visit all rooms (living)``) stay."""
    if not 0 <= rank < len(goals):
        return f"goal {rank}"
    text = f"goal {rank}: {goals[rank]}"
    if len(text) <= GOAL_LABEL_WIDTH:
        return text
    tail = GOAL_LABEL_WIDTH // 2
    return text[: GOAL_LABEL_WIDTH - tail - 1].rstrip() + "…" + text[-tail:].lstrip()


def render_strategy(
    aut: Automaton,
    path: str | os.PathLike[str],
    *,
    title: str = "strategy",
    region_points: dict[str, tuple[float, float]] | None = None,
    places: Callable[[str], str] | None = None,
    goals: Sequence[str] = (),
) -> Path:
    """The strategy automaton: states (id, region, true propositions), transitions, goals.

    With ``region_points`` (piece -> point of the map) each state sits on a ring around its
    region's place, so the picture reads like the map, labelled by ``places`` (piece -> the
    region's name, :class:`~fprimepy.logic.PlaceNames`); without, the states form a ring per goal.
    States are coloured by the goal they pursue, whose sentence (``goals``, by rank) the legend
    gives; initial states have a thick black border; a state that may stay as it is shows a
    ``↺``. The title counts the transitions as ``fprimepy verify`` does (:func:`strategy_caption`).
    """
    from matplotlib import colormaps
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch

    positions = _strategy_layout(aut, region_points)
    xs = [p[0] for p in positions.values()]
    ys = [p[1] for p in positions.values()]
    w, h = max(xs) - min(xs), max(ys) - min(ys)
    aspect = h / w if w > 0 else 1.0
    n = len(aut.states)
    width = min(26.0, max(9.0, 1.3 * math.sqrt(n) + 6.0))
    figure = Figure(figsize=(width, max(5.0, width * min(1.2, max(0.5, aspect)) + 0.8)), dpi=80)
    ax = figure.add_axes((0.01, 0.01, 0.98, 0.93))
    ax.axis("off")
    ax.set_aspect("equal" if w > 0 and h > 0 else "auto")
    pad = 0.08 * max(w, h, 1.0)
    ax.set_xlim(min(xs) - pad, max(xs) + pad)
    ax.set_ylim(min(ys) - pad, max(ys) + pad)
    ranks = sorted({s.rank for s in aut.states.values()})
    cmap = colormaps["tab10"]
    colour = {r: cmap(i % 10) for i, r in enumerate(ranks)}
    initial = set(aut.initial)
    bits = set(aut.region_encoding.bits) if aut.region_encoding is not None else set()
    for sid, state in aut.states.items():
        for nxt in state.successors:
            if nxt == sid:
                continue  # drawn as the state's ↺
            ax.add_patch(
                FancyArrowPatch(
                    positions[sid],
                    positions[nxt],
                    arrowstyle="-|>",
                    mutation_scale=7,
                    color="0.55",
                    lw=0.5,
                    alpha=0.55,
                    shrinkA=9,
                    shrinkB=9,
                    connectionstyle="arc3,rad=0.12",
                    zorder=1,
                )
            )
    for sid, state in aut.states.items():
        x, y = positions[sid]
        ax.plot(
            x,
            y,
            marker="o",
            ms=17,
            color=colour[state.rank],
            alpha=0.55,
            zorder=2,
            mec="black" if sid in initial else "white",
            mew=3.0 if sid in initial else 0.5,
        )
        true = [v for v in aut.env_vars if state.inputs.get(v)] + [
            v for v in aut.sys_vars if v not in bits and state.outputs.get(v)
        ]
        loop = " ↺" if sid in state.successors else ""
        ax.text(
            x,
            y,
            f"{sid}{loop}",
            ha="center",
            va="center",
            fontsize=7,
            fontweight="bold",
            zorder=3,
            parse_math=False,
        )
        if true:
            ax.text(
                x,
                y - 0.045 * max(w, h, 1.0) * 0.35,
                "\n".join(true),
                ha="center",
                va="top",
                fontsize=5.5,
                zorder=3,
                parse_math=False,
                color="0.2",
            )
    if region_points:
        for region, (x, y) in region_points.items():
            if any(aut.region(s) == region for s in aut.states):
                ax.text(
                    x,
                    y,
                    places(region) if places is not None else region,
                    ha="center",
                    va="center",
                    fontsize=11,
                    color="0.5",
                    alpha=0.6,
                    fontweight="bold",
                    zorder=0,
                    parse_math=False,
                )
    handles = [
        Line2D(
            [],
            [],
            marker="o",
            ls="none",
            ms=10,
            color=colour[r],
            alpha=0.6,
            label=goal_label(r, goals),
        )
        for r in ranks
    ]
    handles.append(
        Line2D(
            [],
            [],
            marker="o",
            ls="none",
            ms=10,
            mfc="white",
            mec="black",
            mew=3,
            label="initial state",
        )
    )
    ax.legend(handles=handles, loc="upper left", fontsize=9, framealpha=0.8)
    figure.suptitle(strategy_caption(aut, title), fontsize=13)
    return _save(figure, Path(path))
