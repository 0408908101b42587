"""``svgshade shade``: shade one SVG drawing from clicks."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from svgshade.errors import InputError
from svgshade.layers import DEFAULT_INVISIBLE_LAYER
from svgshade.limits import DEFAULT_MAX_BYTES
from svgshade.paint import SHADE_PAINT, SHADOW_PAINT

from . import options


def shade(
    input: Annotated[Path, typer.Argument(metavar="IN.svg", help="The SVG drawing to shade (never modified).")],
    output: Annotated[Path, typer.Option("-o", "--output", metavar="OUT.svg", help="Where to write the shaded SVG.")],
    seed: Annotated[
        Optional[list[str]], typer.Option("--seed", metavar="X,Y", help="A click X,Y inside an area, in root user units. Repeatable.")
    ] = None,
    concave_seed: Annotated[
        Optional[list[str]],
        typer.Option("--concave-seed", metavar="X,Y", help="A click for a concave shade (toward the light). Repeatable."),
    ] = None,
    shadow: Annotated[
        Optional[list[str]],
        typer.Option(
            "--shadow", metavar="X1,Y1:X2,Y2", help="A drag from the casting area to the receiving one. Repeatable."
        ),
    ] = None,
    light: Annotated[Optional[str], typer.Option("--light", metavar="X,Y,Z", help="A point light X,Y,Z (Z > 0: in front).")] = None,
    sun: Annotated[Optional[str], typer.Option("--sun", metavar="AZ,EL", help="A sun AZ,EL in degrees (AZ 0: from the right).")] = None,
    color: Annotated[str, typer.Option("--color", metavar="#RRGGBB", help="Shade colour, #RRGGBB.")] = SHADE_PAINT.color,
    opacity: Annotated[float, typer.Option("--opacity", min=0.0, max=1.0, help="Shade opacity, 0..1.")] = SHADE_PAINT.opacity,
    shadow_color: Annotated[str, typer.Option("--shadow-color", metavar="#RRGGBB", help="Shadow colour.")] = SHADOW_PAINT.color,
    shadow_opacity: Annotated[
        float, typer.Option("--shadow-opacity", min=0.0, max=1.0, help="Shadow opacity, 0..1.")
    ] = SHADOW_PAINT.opacity,
    layer: Annotated[
        Optional[list[str]], typer.Option("--layer", metavar="NAME", help="Only strokes of this layer bound the shades. Repeatable.")
    ] = None,
    invisible_layer: Annotated[
        str, typer.Option("--invisible-layer", metavar="NAME", help="Layer whose lines bound shades but stay invisible.")
    ] = DEFAULT_INVISIBLE_LAYER,
    max_bytes: Annotated[int, typer.Option("--max-bytes", min=1, help="Refuse input files larger than this.")] = DEFAULT_MAX_BYTES,
) -> None:
    """Shade the clicked areas of one drawing and cast the dragged shadows.

    --seed shades sit away from the light, --concave-seed ones toward it; --shadow
    drags go from the casting area to the receiving one. Shades are named shade-1, shade-2, ... (--seed ones first, then --concave-seed ones),
    shadows shadow-1, shadow-2, ... With no clicks given, the circles (clicks) and lines
    (drags) drawn in the drawing's 'svgshade' layer are used, named by their label or id.
    """
    import svgshade
    from svgshade.drawing import MarkKind

    the_light = options.light(light, sun)
    # (name, point, concave) clicks and (name, start, end) drags, from the options...
    clicks = [(f"shade-{i}", options.point(s), False) for i, s in enumerate(seed or [], start=1)]
    clicks += [(f"shade-{len(clicks) + i}", options.point(s), True) for i, s in enumerate(concave_seed or [], start=1)]
    drags = [(f"shadow-{i}", *options.drag(s)) for i, s in enumerate(shadow or [], start=1)]
    paint = options.paint(color, opacity, "--color")
    shadow_paint = options.paint(shadow_color, shadow_opacity, "--shadow-color")
    if output.resolve() == input.resolve():
        raise InputError("the output would overwrite the input; choose another output file", output)
    drawing = svgshade.read_svg(input, max_bytes=max_bytes)
    if not (clicks or drags):
        # ...or drawn in the drawing: circles in its svgshade layer are clicks, lines drags.
        clicks = [(m.name, m.points[0], False) for m in drawing.marks if m.kind is MarkKind.SEED]
        drags = [(m.name, *m.points) for m in drawing.marks if m.kind is MarkKind.DRAG]
        if not (clicks or drags):
            raise InputError(
                "no clicks: give --seed X,Y (or --concave-seed, --shadow), or draw circles in a layer labelled 'svgshade'",
                input,
            )
    bounds = {"layers": layer or None, "invisible_layer": invisible_layer}
    items: list = [
        svgshade.build_shade(drawing, the_light, xy, name=name, concave=concave, **bounds) for name, xy, concave in clicks
    ]
    items += [svgshade.build_shadow(drawing, the_light, a, b, name=name, **bounds) for name, a, b in drags]
    paints = {name: paint for name, _, _ in clicks} | {name: shadow_paint for name, _, _ in drags}
    svgshade.write_svg(drawing, items, output, paints, invisible_layer=invisible_layer)
    typer.echo(f"wrote {output} ({_count(len(clicks), 'shade')}{', ' + _count(len(drags), 'shadow') if drags else ''})")


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'s' if n != 1 else ''}"
