"""``svgshade shade``: shade one SVG drawing from clicks."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

import svgshade
from svgshade.safexml import DEFAULT_MAX_BYTES

from . import options


def shade(
    input: Annotated[Path, typer.Argument(metavar="IN.svg", help="The SVG drawing to shade (never modified).")],
    output: Annotated[Path, typer.Option("-o", "--output", metavar="OUT.svg", help="Where to write the shaded SVG.")],
    seed: Annotated[
        Optional[list[str]], typer.Option("--seed", metavar="X,Y", help="A click X,Y inside an area, in root user units. Repeatable.")
    ] = None,
    light: Annotated[Optional[str], typer.Option("--light", metavar="X,Y,Z", help="A point light X,Y,Z (Z > 0: in front).")] = None,
    sun: Annotated[Optional[str], typer.Option("--sun", metavar="AZ,EL", help="A sun AZ,EL in degrees (AZ 0: from the right).")] = None,
    color: Annotated[str, typer.Option("--color", metavar="#RRGGBB", help="Shade colour, #RRGGBB.")] = svgshade.Paint().color,
    opacity: Annotated[float, typer.Option("--opacity", min=0.0, max=1.0, help="Shade opacity, 0..1.")] = svgshade.Paint().opacity,
    layer: Annotated[
        Optional[list[str]], typer.Option("--layer", metavar="NAME", help="Only strokes of this layer bound the shades. Repeatable.")
    ] = None,
    invisible_layer: Annotated[
        str, typer.Option("--invisible-layer", metavar="NAME", help="Layer whose lines bound shades but stay invisible.")
    ] = "invisible",
    max_bytes: Annotated[int, typer.Option("--max-bytes", min=1, help="Refuse input files larger than this.")] = DEFAULT_MAX_BYTES,
) -> None:
    """Shade the areas clicked with --seed, on the side away from the light."""
    the_light = options.light(light, sun)
    if not seed:
        raise typer.BadParameter("give at least one --seed X,Y", param_hint="--seed")
    seeds = [options.point(s) for s in seed]
    try:
        paint = svgshade.Paint(color, opacity)
    except svgshade.InputError as exc:
        raise typer.BadParameter(exc.message, param_hint="--color") from None
    if output.resolve() == input.resolve():
        raise svgshade.InputError("the output would overwrite the input; choose another output file", output)
    drawing = svgshade.read_svg(input, max_bytes=max_bytes)
    shades = [
        svgshade.build_shade(
            drawing, the_light, xy, name=f"shade-{i}", layers=layer or None, invisible_layer=invisible_layer
        )
        for i, xy in enumerate(seeds, start=1)
    ]
    svgshade.write_svg(drawing, shades, output, paint, invisible_layer=invisible_layer)
    typer.echo(f"wrote {output} ({len(shades)} shade{'s' if len(shades) != 1 else ''})")
