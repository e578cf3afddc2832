"""Graphviz DOT picture of a strategy automaton.

Each state is a box labelled with its id, its region (when the automaton has a region encoding), the
propositions that are true in it (sensors first, then actions and customs; region bits are shown as
the region instead) and the goal it pursues (``goal j``; ``(i,j)`` in a counterstrategy). Initial
states are drawn bold, with an arrow from an invisible start point.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from fprimepy.logic.automaton import Automaton, AutState, CounterAutState

__all__ = ("to_dot",)


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _label(aut: Automaton, state: AutState, places: Callable[[str], str] | None) -> str:
    bits = set(aut.region_encoding.bits) if aut.region_encoding is not None else set()
    lines = [f"{state.id}"]
    region = aut.region(state.id)
    if region is not None:
        lines.append(f"@{places(region) if places is not None else region}")
    sensed = [v for v in aut.env_vars if state.inputs[v]]
    done = [v for v in aut.sys_vars if v not in bits and state.outputs[v]]
    if sensed:
        lines.append(", ".join(sensed))
    if done:
        lines.append(", ".join(done))
    if isinstance(state, CounterAutState):
        lines.append(f"rank ({state.env_goal},{state.rank})")
    else:
        lines.append(f"goal {state.rank}")
    return "\n".join(lines)


def to_dot(
    aut: Automaton,
    *,
    name: str = "strategy",
    places: Callable[[str], str] | None = None,
    goals: Sequence[str] = (),
) -> str:
    """The automaton as a DOT ``digraph`` (states in id order).

    ``places`` names a state's region for people (piece -> ``porch``); ``goals`` (the sentence
    of each goal, by rank) become the graph's label, one line per goal.
    """
    initial = set(aut.initial) if aut.meta.get("initial") != "by-valuation" else set()
    out = [f"digraph {_quote(name)} {{", "  node [shape=box, fontname=Helvetica];"]
    if goals:
        # each line left-justified (DOT's \l), the text escaped as in every other label
        legend = "".join(_quote(f"goal {j}: {text}")[1:-1] + "\\l" for j, text in enumerate(goals))
        out.append(f'  label="{legend}"; labelloc=b; labeljust=l;')
    for sid in sorted(aut.states):
        attrs = [f"label={_quote(_label(aut, aut.states[sid], places))}"]
        if sid in initial:
            attrs.append("penwidth=2")
        out.append(f"  s{sid} [{', '.join(attrs)}];")
    for sid in sorted(initial):
        out.append(f"  start{sid} [shape=point, style=invis];")
        out.append(f"  start{sid} -> s{sid};")
    for sid in sorted(aut.states):
        for t in aut.states[sid].successors:
            out.append(f"  s{sid} -> s{t};")
    out.append("}")
    return "\n".join(out) + "\n"
