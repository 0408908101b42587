"""``svgshade areas``: every area of a drawing, numbered, with a good click in each; a map."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from svgshade.errors import InputError
from svgshade.io.layers import DEFAULT_INVISIBLE_LAYER
from svgshade.io.limits import DEFAULT_MAX_BYTES

from . import options
from .output import emit, say, warn


def areas(
    input: Annotated[Path, typer.Argument(metavar="IN.svg", help="The SVG drawing (never modified).")],
    output: Annotated[
        Path | None,
        typer.Option("-o", "--output", metavar="MAP.png|MAP.svg", help="Draw the areas' outlines and numbers."),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="List the areas as JSON.")] = False,
    width: Annotated[int, typer.Option("--width", min=64, max=8192, help="Width of a PNG map, pixels.")] = 800,
    layer: Annotated[
        list[str] | None, typer.Option("--layer", metavar="NAME", help="Only these layers bound areas. Repeatable.")
    ] = None,
    invisible_layer: Annotated[
        str, typer.Option("--invisible-layer", metavar="NAME", help="Layer of invisible lines.")
    ] = DEFAULT_INVISIBLE_LAYER,
    close_gaps: Annotated[
        float, typer.Option("--close-gaps", metavar="SIZE", min=0.0, help="Close gaps up to this size (user units).")
    ] = 0.0,
    max_bytes: options.MaxBytes = DEFAULT_MAX_BYTES,
    limit: options.LimitSettings = None,
) -> None:
    """List every area a click can shade: its number, paint, size and a point deep inside it.

    The number is what --seed area:N means; the point is a good click. -o draws them.
    """
    import svgshade
    from svgshade.animation.preview import area_map_image, to_png_bytes
    from svgshade.geometry.analysis import Analysis
    from svgshade.geometry.areas import Bounds
    from svgshade.geometry.catalog import list_areas, map_document, parts
    from svgshade.io.files import atomic_write
    from svgshade.io.writer import packed_for, serialize

    if output is not None and output.suffix.lower() not in (".png", ".svg", ".svgz"):
        raise InputError("a map is a .png or .svg file", output)
    drawing = svgshade.read_svg(input, limits=options.limits(limit, max_bytes))
    bounds = Bounds.of(layer or None, invisible_layer, close_gaps)
    analysis = Analysis(drawing)
    entries = list_areas(analysis, bounds)
    part_of = parts(analysis, entries, bounds)
    for line in analysis.left_out():
        warn(line)
    if as_json:
        rows = [
            {"number": e.number, "paint": e.paint, "size": round(e.size, 6), "point": [round(v, 6) for v in e.point]}
            | ({"part": list(part_of[e.number])} if e.number in part_of else {})
            for e in entries
        ]
        emit(json.dumps({"file": str(input), "areas": rows}, indent=2))
    else:
        say(f"{len(entries)} area{'s' if len(entries) != 1 else ''} in {input} (click: --seed area:N)")
        for e in entries:
            x, y = e.point
            part = f"  one form with {'+'.join(map(str, part_of[e.number]))}" if e.number in part_of else ""
            say(f"{e.number:>4}  {e.paint or 'unpainted':<18} {e.size:>12.6g}  at {x:.6g},{y:.6g}{part}")
    if output is not None:
        if output.suffix.lower() == ".png":
            data = to_png_bytes(area_map_image(drawing, entries, width))
        else:
            data = packed_for(output, serialize(map_document(drawing, entries)))
        atomic_write(output, data, [input])
        if not as_json:
            say(f"wrote {output}")
