"""``svgshade shade``: shade one SVG drawing from clicks."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from svgshade.constructions import DEFAULT_CONSTRUCTION
from svgshade.errors import InputError
from svgshade.io.layers import DEFAULT_INVISIBLE_LAYER
from svgshade.io.limits import DEFAULT_MAX_BYTES
from svgshade.paint import SHADE_PAINT, SHADOW_PAINT

from . import options

if TYPE_CHECKING:
    pass
from .output import say, warn


def shade(
    input: Annotated[Path, typer.Argument(metavar="IN.svg", help="The SVG drawing to shade (never modified).")],
    output: Annotated[Path, typer.Option("-o", "--output", metavar="OUT.svg", help="Where to write the shaded SVG.")],
    seed: Annotated[
        list[str] | None,
        options.clicks(
            "--seed",
            "A click X,Y inside an area, in root user units; area:N (see svgshade areas), or area:N+M+... "
            "for those areas as one form; or id:NAME, the area the element of that id paints or encloses. "
            "Repeatable.",
        ),
    ] = None,
    concave_seed: Annotated[
        list[str] | None,
        options.clicks("--concave-seed", "A click for a concave shade (toward the light). Repeatable."),
    ] = None,
    marking: Annotated[
        list[str] | None,
        options.clicks(
            "--marking",
            "A click for a marking painted on the form under it (an eye, a stripe): shaded as --seed is, "
            "casting no shadow with --cast-shadows. Repeatable.",
        ),
    ] = None,
    shadow: Annotated[
        list[str] | None,
        typer.Option(
            "--shadow", metavar="X1,Y1:X2,Y2", help="A drag from the casting area to the receiving one. Repeatable."
        ),
    ] = None,
    light: Annotated[
        list[str] | None,
        typer.Option("--light", metavar="X,Y,Z", help="A point light X,Y,Z (Z > 0: in front). Repeatable: see --sun."),
    ] = None,
    sun: Annotated[
        list[str] | None,
        typer.Option(
            "--sun",
            metavar="AZ,EL",
            help="A sun AZ,EL in degrees (AZ 0: from the right). Repeatable, with --light too: several key "
            "lights, and each shade is where none of them reaches.",
        ),
    ] = None,
    color: Annotated[
        str | None,
        typer.Option(
            "--color",
            metavar="#RRGGBB",
            help=f"The overlay's shade colour, #RRGGBB (default {SHADE_PAINT.color}); given, it asks for the "
            "overlay unless --paint palette says otherwise.",
        ),
    ] = None,
    opacity: Annotated[
        float | None,
        typer.Option(
            "--opacity",
            min=0.0,
            max=1.0,
            help=f"The overlay's shade opacity, 0..1 (default {SHADE_PAINT.opacity:g}); given, it asks for the "
            "overlay.",
        ),
    ] = None,
    shadow_color: Annotated[
        str | None,
        typer.Option(
            "--shadow-color", metavar="#RRGGBB", help=f"The overlay's shadow colour (default {SHADOW_PAINT.color})."
        ),
    ] = None,
    shadow_opacity: Annotated[
        float | None,
        typer.Option(
            "--shadow-opacity",
            min=0.0,
            max=1.0,
            help=f"The overlay's shadow opacity, 0..1 (default {SHADOW_PAINT.opacity:g}).",
        ),
    ] = None,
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
    creases: Annotated[
        bool,
        typer.Option(
            "--creases",
            help="Lines drawn inside a form (a nose, a fold, a seam) crease its surface: the shade follows the fold.",
        ),
    ] = False,
    parts: Annotated[
        bool,
        typer.Option(
            "--parts",
            help="A form's thin necks (a head on its neck, a hand at its wrist) part its surface: each part is "
            "a volume of its own.",
        ),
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
    tones: Annotated[
        str | None,
        typer.Option(
            "--tones",
            metavar="shadow,shadow2,highlight",
            help="Tones besides the shade, each its own path: shadow2 (the core shadow, n.l < -0.5) and highlight "
            "(n.l > 0.85), read off the form's surface.",
        ),
    ] = None,
    rim: Annotated[
        str | None,
        typer.Option(
            "--rim",
            metavar="AZ,EL",
            help="A rim light, a sun behind the drawing (elevation below 0): a rim tone along the silhouette on "
            "its side (its width: --tone rim=T, default 0.2).",
        ),
    ] = None,
    tone: Annotated[
        list[str] | None,
        typer.Option("--tone", metavar="NAME=T", help="A tone's threshold on n.l, -1..1 (shadow2=-0.4). Repeatable."),
    ] = None,
    paint_mode: Annotated[
        str | None,
        typer.Option(
            "--paint",
            metavar="overlay|palette",
            help="palette (the default): each tone painted opaque in the tone colour of the paint under it "
            "(--palette, else a colour model); overlay (the default once a colour or opacity is given): one "
            "translucent colour a shade (--color, --opacity).",
        ),
    ] = None,
    palette_file: Annotated[
        Path | None,
        typer.Option(
            "--palette",
            metavar="FILE.yaml",
            help="Paints to their tones' colours ('#e8c39e': {shadow: '#b98a6e', shadow2: ..., highlight: ...}); "
            "implies --paint palette.",
        ),
    ] = None,
    edge: Annotated[
        str,
        typer.Option(
            "--edge",
            metavar="hard|soft[=W]",
            help="soft: blur each shade's edge by W user units (default a hundredth of the drawing's size), "
            "clipped to its area; Inkscape renders it.",
        ),
    ] = "hard",
    trace: Annotated[
        bool,
        typer.Option(
            "--trace", help="Also draw each tone's terminator as a trace line (blue shadows, red highlights)."
        ),
    ] = False,
    hide_trace: Annotated[
        bool, typer.Option("--hide-trace", help="Write the Trace layer hidden (with --trace).")
    ] = False,
    cast_shadows: Annotated[
        bool,
        typer.Option(
            "--cast-shadows",
            help="Each shaded form drawn over another shaded form casts its shadow on it (the stacking order "
            "says what is in front); a --shadow drag overrides the pair it joins.",
        ),
    ] = False,
    depth_gap: Annotated[
        list[str] | None,
        typer.Option(
            "--depth-gap",
            metavar="SHARE|FRONT:BACK=SHARE",
            help="With --cast-shadows: how far in front a form lies of the one it is drawn over, as a share of "
            "its inscribed radius (default 0.25); FRONT:BACK=SHARE sets one pair (shade-1:shade-2=0.6). Repeatable.",
        ),
    ] = None,
    max_bytes: options.MaxBytes = DEFAULT_MAX_BYTES,
    limit: options.LimitSettings = None,
) -> None:
    """Shade the clicked areas of one drawing and cast the dragged shadows.

    --seed shades sit away from the light, --concave-seed ones toward it, --marking ones
    as --seed ones do, casting nothing; --shadow drags go from the casting area to the
    receiving one. Shades are named shade-1, shade-2, ... (--seed ones first, then
    --concave-seed ones, then --marking ones), shadows shadow-1,
    shadow-2, ... With no clicks given, the circles (clicks) and lines
    (drags) drawn in the drawing's 'svgshade' layer are used, named by their label or id.
    """
    from svgshade.animation.animate import shade_drawing
    from svgshade.animation.job import Job, LightTrack, ShadeJob, ShadowJob
    from svgshade.animation.report import Status
    from svgshade.io.files import same_file
    from svgshade.paint import TraceStyle

    key, *other_keys = options.key_lights(light, sun)
    chosen = options.construction(construction, walk)
    paint = options.paint(color, opacity, "--color", SHADE_PAINT)
    shadow_paint = options.paint(shadow_color, shadow_opacity, "--shadow-color", SHADOW_PAINT)
    overlay_asked = any(v is not None for v in (color, opacity, shadow_color, shadow_opacity))
    layers = tuple(layer) if layer else None
    # The clicks and drags, from the options (with none, the drawing's own: see shade_drawing).
    kinds = [(seed, "seed"), (concave_seed, "concave"), (marking, "marking")]
    clicks = [(options.click(s), kind) for given, kind in kinds for s in given or []]
    shades = tuple(
        ShadeJob.of(
            f"shade-{i}",
            {1: at},
            paint,
            concave=kind == "concave",
            layers=layers,
            construction=chosen,
            creases=creases,
            parts=parts,
            marking=kind == "marking",
        )
        for i, (at, kind) in enumerate(clicks, start=1)
    )
    shadows = tuple(
        ShadowJob.of(f"shadow-{i}", {1: options.drag(s)}, shadow_paint, layers=layers)
        for i, s in enumerate(shadow or [], start=1)
    )
    if same_file(output, input):
        raise InputError("the output would overwrite the input; choose another output file", output)
    cast = options.cast(cast_shadows, depth_gap)
    named = {s.name for s in shades}
    unknown = cast.unknown_pair(named) if cast is not None else None
    if cast is not None and unknown is not None:
        front, back, _ = cast.pairs[unknown[0]]
        known = ", ".join(sorted(named)) or "none"
        raise typer.BadParameter(f"names shades that are not clicked: {front}:{back} (shades: {known})",
                                 param_hint="--depth-gap")  # fmt: skip
    in_front = cast.marking_in_front({s.name for s in shades if s.marking}) if cast is not None else None
    if in_front is not None:
        message = f"{in_front[1]} is a --marking and casts nothing, so has no gap"
        raise typer.BadParameter(message, param_hint="--depth-gap")
    # One drawing is a job of one frame, run by the path every job takes.
    job = Job.of_drawing(
        input, output.parent, key, other_keys=tuple(LightTrack(((1, k),)) for k in other_keys),
        shades=shades, shadows=shadows,
        invisible_layer=invisible_layer, close_gaps=close_gaps, tones=options.tones(tones, tone, rim),
        trace=TraceStyle(shown=not hide_trace) if trace or hide_trace else None,
        palette=options.palette(paint_mode, palette_file, overlay_asked), soft=options.soft_edge(edge, input),
        cast=cast,
    )  # fmt: skip
    warnings: list[str] = []
    try:
        result = shade_drawing(job, output, warn=warnings.append, limits=options.limits(limit, max_bytes))
    finally:  # what was warned before a refusal explains it (a shape left out under a click)
        for message in warnings:
            warn(message)
    empty = sum(1 for e in result.shades if e.status is Status.EMPTY)
    counts = [_count(len(result.shades), "shade"), *([_count(len(result.shadows), "shadow")] if result.shadows else [])]
    if empty:
        counts.insert(1, "empty" if len(result.shades) == 1 else f"{empty} of them empty")
    say(f"wrote {output} ({', '.join(counts)})")


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'s' if n != 1 else ''}"
