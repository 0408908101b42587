"""``svgshade shade``: shade one SVG drawing from clicks."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, NamedTuple

import typer

from svgshade.constructions import DEFAULT_CONSTRUCTION
from svgshade.errors import InputError
from svgshade.io.layers import DEFAULT_INVISIBLE_LAYER
from svgshade.io.limits import DEFAULT_MAX_BYTES
from svgshade.paint import SHADE_PAINT, SHADOW_PAINT

from . import options

if TYPE_CHECKING:
    import svgshade
    from svgshade.clicks import ClickAt
    from svgshade.drawing import Point
from .output import say


def shade(
    input: Annotated[Path, typer.Argument(metavar="IN.svg", help="The SVG drawing to shade (never modified).")],
    output: Annotated[Path, typer.Option("-o", "--output", metavar="OUT.svg", help="Where to write the shaded SVG.")],
    seed: Annotated[
        list[str] | None,
        typer.Option(
            "--seed",
            metavar="X,Y|area:N|id:NAME",
            help="A click X,Y inside an area, in root user units; area:N (see svgshade areas), or area:N+M+... "
            "for those areas as one form; or id:NAME, the area the element of that id paints or encloses. "
            "Repeatable.",
        ),
    ] = None,
    concave_seed: Annotated[
        list[str] | None,
        typer.Option(
            "--concave-seed",
            metavar="X,Y|area:N|id:NAME",
            help="A click for a concave shade (toward the light). Repeatable.",
        ),
    ] = None,
    shadow: Annotated[
        list[str] | None,
        typer.Option(
            "--shadow", metavar="X1,Y1:X2,Y2", help="A drag from the casting area to the receiving one. Repeatable."
        ),
    ] = None,
    light: Annotated[
        str | None, typer.Option("--light", metavar="X,Y,Z", help="A point light X,Y,Z (Z > 0: in front).")
    ] = None,
    sun: Annotated[
        str | None, typer.Option("--sun", metavar="AZ,EL", help="A sun AZ,EL in degrees (AZ 0: from the right).")
    ] = None,
    color: Annotated[
        str, typer.Option("--color", metavar="#RRGGBB", help="Shade colour, #RRGGBB.")
    ] = SHADE_PAINT.color,
    opacity: Annotated[
        float, typer.Option("--opacity", min=0.0, max=1.0, help="Shade opacity, 0..1.")
    ] = SHADE_PAINT.opacity,
    shadow_color: Annotated[
        str, typer.Option("--shadow-color", metavar="#RRGGBB", help="Shadow colour.")
    ] = SHADOW_PAINT.color,
    shadow_opacity: Annotated[
        float, typer.Option("--shadow-opacity", min=0.0, max=1.0, help="Shadow opacity, 0..1.")
    ] = SHADOW_PAINT.opacity,
    layer: Annotated[
        list[str] | None,
        typer.Option("--layer", metavar="NAME", help="Only strokes of this layer bound the shades. Repeatable."),
    ] = None,
    invisible_layer: Annotated[
        str,
        typer.Option("--invisible-layer", metavar="NAME", help="Layer whose lines bound shades but stay invisible."),
    ] = DEFAULT_INVISIBLE_LAYER,
    construction: Annotated[
        str,
        typer.Option(
            "--construction",
            metavar="surface|chords|walk",
            help="How each shade is built: read off the form's inflated surface (the default), "
            "Eq. 1 on every chord of the area, or the paper's single walk from the click.",
        ),
    ] = DEFAULT_CONSTRUCTION,
    walk: Annotated[
        bool, typer.Option("--walk", help="Short for --construction walk: the paper's single walk from each click.")
    ] = False,
    close_gaps: Annotated[
        float,
        typer.Option(
            "--close-gaps",
            metavar="SIZE",
            min=0.0,
            help="Stroke ends this close to other ink (user units) close areas.",
        ),
    ] = 0.0,
    max_bytes: options.MaxBytes = DEFAULT_MAX_BYTES,
    limit: options.LimitSettings = None,
) -> None:
    """Shade the clicked areas of one drawing and cast the dragged shadows.

    --seed shades sit away from the light, --concave-seed ones toward it; --shadow
    drags go from the casting area to the receiving one. Shades are named shade-1,
    shade-2, ... (--seed ones first, then --concave-seed ones), shadows shadow-1,
    shadow-2, ... With no clicks given, the circles (clicks) and lines
    (drags) drawn in the drawing's 'svgshade' layer are used, named by their label or id.
    """
    import svgshade
    from svgshade.drawing import MarkKind
    from svgshade.io.files import same_file

    the_light = options.light(light, sun)
    chosen = options.construction(construction, walk)
    # The clicks and drags, from the options...
    clicks = [Click(f"shade-{i}", options.click(s), False) for i, s in enumerate(seed or [], start=1)]
    clicks += [
        Click(f"shade-{len(clicks) + i}", options.click(s), True) for i, s in enumerate(concave_seed or [], start=1)
    ]
    drags = [Drag(f"shadow-{i}", *options.drag(s)) for i, s in enumerate(shadow or [], start=1)]
    paint = options.paint(color, opacity, "--color")
    shadow_paint = options.paint(shadow_color, shadow_opacity, "--shadow-color")
    if same_file(output, input):
        raise InputError("the output would overwrite the input; choose another output file", output)
    drawing = svgshade.read_svg(input, limits=options.limits(limit, max_bytes))
    if not (clicks or drags):
        # ...or drawn in the drawing: circles in its svgshade layer are clicks, lines drags.
        clicks = [Click(m.name, m.points[0], False) for m in drawing.marks if m.kind is MarkKind.SEED]
        drags = [Drag(m.name, m.points[0], m.points[1]) for m in drawing.marks if m.kind is MarkKind.DRAG]
        if not (clicks or drags):
            raise InputError(
                "no clicks: give --seed X,Y (or --concave-seed, --shadow), "
                "or draw circles in a layer labelled 'svgshade'",
                input,
            )
    layers = layer or None
    if any(not isinstance(c.at, tuple) for c in clicks):
        clicks = _placed(clicks, drawing, input, layers, invisible_layer, close_gaps)
    try:  # a click's error names the drawing it was made on
        items: list[svgshade.Shade | svgshade.Shadow] = [
            svgshade.build_shade(
                drawing,
                the_light,
                c.point,
                name=c.name,
                concave=c.concave,
                layers=layers,
                invisible_layer=invisible_layer,
                close_gaps=close_gaps,
                construction=chosen,
                joined=c.joined,
            )
            for c in clicks
        ]
        items += [
            svgshade.build_shadow(
                drawing,
                the_light,
                d.start,
                d.end,
                name=d.name,
                layers=layers,
                invisible_layer=invisible_layer,
                close_gaps=close_gaps,
            )
            for d in drags
        ]
    except InputError as exc:
        if exc.source is not None:
            raise
        raise InputError(exc.message, input, exc.line, exc.column) from None
    from svgshade.shading.engine import Shade, empty_reason

    empty = [item for item in items if isinstance(item, Shade) and item.geometry.is_empty]
    for item in empty:
        say(f"svgshade: warning: shade '{item.name}' is empty ({empty_reason(item)})", err=True)
    paints = {c.name: paint for c in clicks} | {d.name: shadow_paint for d in drags}
    svgshade.write_svg(drawing, items, output, paints, invisible_layer=invisible_layer)
    counts = [_count(len(clicks), "shade"), *([_count(len(drags), "shadow")] if drags else [])]
    if empty:
        counts.insert(1, "empty" if len(clicks) == 1 else f"{len(empty)} of them empty")
    say(f"wrote {output} ({', '.join(counts)})")


def _placed(
    clicks: list[Click],
    drawing: svgshade.Drawing,
    input: Path,
    layers: list[str] | None,
    invisible_layer: str,
    close_gaps: float,
) -> list[Click]:
    """The clicks given by area number, area union or element id, placed at points."""
    from svgshade.geometry.areas import InkKey
    from svgshade.geometry.catalog import list_areas, placed

    entries = list_areas(drawing, InkKey.of(layers, invisible_layer, close_gaps))

    def place(c: Click) -> Click:
        first, *more = placed(c.at, entries, drawing, str(input))
        return c._replace(at=first, joined=tuple(more))

    return [place(c) for c in clicks]


class Click(NamedTuple):
    """A click for a shade: its name, where (a point, or the number of an area), and whether
    the shade is concave."""

    name: str
    at: ClickAt  # a point, an area's number or union, or an element's id (svgshade.clicks)
    concave: bool
    joined: tuple[Point, ...] = ()  # clicks in the further areas of a union

    @property
    def point(self) -> Point:
        """Where the click is, once any area number has been placed."""
        if not isinstance(self.at, tuple):
            raise InputError(f"{self.at} was not placed on the drawing")
        return self.at


class Drag(NamedTuple):
    """A drag for a shadow: its name, from the casting area to the receiving one."""

    name: str
    start: Point
    end: Point


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'s' if n != 1 else ''}"
