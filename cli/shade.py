"""``svgshade shade``: shade one SVG drawing from clicks."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

import svgshade
from svgshade.safexml import DEFAULT_MAX_BYTES
from svgshade.writer import SHADOW_PAINT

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
    color: Annotated[str, typer.Option("--color", metavar="#RRGGBB", help="Shade colour, #RRGGBB.")] = svgshade.Paint().color,
    opacity: Annotated[float, typer.Option("--opacity", min=0.0, max=1.0, help="Shade opacity, 0..1.")] = svgshade.Paint().opacity,
    shadow_color: Annotated[str, typer.Option("--shadow-color", metavar="#RRGGBB", help="Shadow colour.")] = SHADOW_PAINT.color,
    shadow_opacity: Annotated[
        float, typer.Option("--shadow-opacity", min=0.0, max=1.0, help="Shadow opacity, 0..1.")
    ] = SHADOW_PAINT.opacity,
    layer: Annotated[
        Optional[list[str]], typer.Option("--layer", metavar="NAME", help="Only strokes of this layer bound the shades. Repeatable.")
    ] = None,
    invisible_layer: Annotated[
        str, typer.Option("--invisible-layer", metavar="NAME", help="Layer whose lines bound shades but stay invisible.")
    ] = "invisible",
    max_bytes: Annotated[int, typer.Option("--max-bytes", min=1, help="Refuse input files larger than this.")] = DEFAULT_MAX_BYTES,
) -> None:
    """Shade the areas clicked with --seed (away from the light) and --concave-seed (toward it),
    and cast the shadows dragged with --shadow.

    Shades are named shade-1, shade-2, ... (--seed ones first, then --concave-seed ones),
    shadows shadow-1, shadow-2, ...
    """
    the_light = options.light(light, sun)
    if not (seed or concave_seed or shadow):
        raise typer.BadParameter("give at least one --seed X,Y (or --concave-seed, --shadow)", param_hint="--seed")
    clicks = [(options.point(s), False) for s in seed or []] + [(options.point(s), True) for s in concave_seed or []]
    drags = [options.drag(s) for s in shadow or []]
    paints = {}
    for hint, colour, alpha, names in (
        ("--color", color, opacity, [f"shade-{i}" for i in range(1, len(clicks) + 1)]),
        ("--shadow-color", shadow_color, shadow_opacity, [f"shadow-{i}" for i in range(1, len(drags) + 1)]),
    ):
        try:
            paint = svgshade.Paint(colour, alpha)
        except svgshade.InputError as exc:
            raise typer.BadParameter(exc.message, param_hint=hint) from None
        paints.update({name: paint for name in names})
    if output.resolve() == input.resolve():
        raise svgshade.InputError("the output would overwrite the input; choose another output file", output)
    drawing = svgshade.read_svg(input, max_bytes=max_bytes)
    bounds = {"layers": layer or None, "invisible_layer": invisible_layer}
    items: list = [
        svgshade.build_shade(drawing, the_light, xy, name=f"shade-{i}", concave=concave, **bounds)
        for i, (xy, concave) in enumerate(clicks, start=1)
    ]
    items += [
        svgshade.build_shadow(drawing, the_light, a, b, name=f"shadow-{i}", **bounds)
        for i, (a, b) in enumerate(drags, start=1)
    ]
    svgshade.write_svg(drawing, items, output, paints, invisible_layer=invisible_layer)
    typer.echo(f"wrote {output} ({_count(len(clicks), 'shade')}{', ' + _count(len(drags), 'shadow') if drags else ''})")


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'s' if n != 1 else ''}"
