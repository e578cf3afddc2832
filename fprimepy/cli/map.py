"""``fprimepy map``: look at a map and decompose it into convex pieces.

::

    fprimepy map show MAP [-o map.png] [--route FROM TO] [--no-decompose]
    fprimepy map decompose MAP [-o OUT.yaml|OUT.json|OUT.regions] [--no-convexify] [--no-decompose]

MAP is an LTLMoP ``.regions`` file or a native ``.yaml``/``.geojson`` map.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from fprimepy.maps import Decomposition, RegionMap

__all__ = ("register",)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = sub.add_parser(
        "map",
        help="show a map or decompose it into convex pieces",
        description="Maps of regions (LTLMoP .regions, YAML or GeoJSON): show them, or decompose them into the convex pieces a mission's strategy moves between.",
    )
    verbs = parser.add_subparsers(dest="map_verb", required=True, metavar="SUBVERB")

    show = verbs.add_parser(
        "show",
        help="print the regions; draw the map and its pieces",
        description="Print a map's regions with their kind, area and number of vertices; with -o, draw the map and its pieces as a PNG.",
    )
    show.add_argument("map", metavar="MAP", help="a .regions, .yaml or .geojson map")
    show.add_argument("-o", "--output", metavar="PNG", help="write the picture here")
    show.add_argument(
        "--route",
        nargs=2,
        metavar=("FROM", "TO"),
        help="draw the shortest path between two pieces",
    )
    show.add_argument("--no-decompose", action="store_true", help="each region is its own piece")
    show.set_defaults(func=_show)

    decompose = verbs.add_parser(
        "decompose",
        help="print the pieces; write the decomposition",
        description="Decompose a map into convex pieces (overlaps split, obstacles removed); print them, and with -o write the pieces, their regions and adjacency as YAML, JSON or LTLMoP .regions.",
    )
    decompose.add_argument("map", metavar="MAP", help="a .regions, .yaml or .geojson map")
    decompose.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="write pieces, mapping and adjacency (.yaml/.json), or an LTLMoP .regions map",
    )
    decompose.add_argument("--no-convexify", action="store_true", help="keep concave pieces whole")
    decompose.add_argument(
        "--no-decompose", action="store_true", help="each region is its own piece"
    )
    decompose.set_defaults(func=_decompose)


def _pieces(args: argparse.Namespace, convexify: bool = True) -> tuple[RegionMap, Decomposition]:
    from fprimepy.maps import as_pieces, decompose, load_map

    region_map = load_map(args.map)
    if args.no_decompose:
        return region_map, as_pieces(region_map)
    return region_map, decompose(region_map, convexify=convexify)


def _show(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.maps import render_map

    region_map, pieces = _pieces(args)
    route = pieces.path(*args.route) if args.route else []
    console = Console(highlight=False)
    console.print(region_map)
    if route:
        console.print("route: " + " -> ".join(route))
    if args.output:
        written = render_map(region_map, pieces, args.output, route=route)
        console.print(f"wrote {written}", markup=False, soft_wrap=True)  # a path, never wrapped
    return 0


def _decompose(args: argparse.Namespace) -> int:
    from rich.console import Console

    from fprimepy.maps.export import check_output, write_decomposition

    if args.output:
        check_output(args.output)
    _, pieces = _pieces(args, convexify=not args.no_convexify)
    console = Console(highlight=False)
    console.print(pieces)
    if args.output:
        written = write_decomposition(pieces, args.output)
        console.print(f"wrote {written}", markup=False, soft_wrap=True)  # a path, never wrapped
    return 0
