"""``svgshade preview-light``: the paper's preview sphere, for one light or several, or a job's."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from . import options
from .output import say

if TYPE_CHECKING:
    from svgshade.animation.job import Job
    from svgshade.light import Light


def preview_light(
    output: Annotated[
        Path, typer.Option("-o", "--output", metavar="SPHERE.svg|.png", help="Where to write the preview.")
    ],
    light: Annotated[
        list[str] | None, typer.Option("--light", metavar="X,Y,Z", help="A point light. Repeatable.")
    ] = None,
    sun: Annotated[
        list[str] | None,
        typer.Option(
            "--sun",
            metavar="AZ,EL",
            help="A sun. An elevation below 0 is behind the drawing: a comic's top light is usually"
            " above and behind (90,-20). Repeatable.",
        ),
    ] = None,
    job: Annotated[
        Path | None, typer.Option("--job", metavar="JOB.yaml", help="One sphere per frame of this job's light.")
    ] = None,
    at: Annotated[str, typer.Option("--at", metavar="X,Y", help="Where the sphere sits, for point lights.")] = "0,0",
    radius: Annotated[
        float, typer.Option("--radius", min=1e-9, max=1e9, help="The sphere's radius in user units.")
    ] = 50.0,
    size: Annotated[int, typer.Option("--size", min=16, max=4096, help="Pixels a sphere, for PNG output.")] = 256,
    together: Annotated[
        bool,
        typer.Option(
            "--together", help="One sphere under every light given, as key lights (a shade where none reaches)."
        ),
    ] = False,
) -> None:
    """Show what a light does to a round shape: a disc shaded by the engine, the light's side marked.

    A job with several key lights (``lights:``) shows each frame's sphere under all of them."""
    from svgshade.animation.job import load_job
    from svgshade.animation.preview import light_sphere, save_document_or_png, sphere_row

    centre = options.point(at)
    given = options.given_lights(light, sun)
    if together and not given:
        raise typer.BadParameter("lights every sphere given by --sun or --light", param_hint="--together")
    # Each sphere's key lights: every light given on one sphere, or one sphere a light.
    keys: list[tuple[Light, ...]] = [tuple(given)] if together else [(each,) for each in given]
    if job is not None:
        loaded = load_job(job)
        count = len(loaded.frames) or _layer_count(loaded)
        keys += [(loaded.light.at(frame), *loaded.other_keys_at(frame)) for frame in range(1, count + 1)]
    if not keys:
        raise typer.BadParameter(
            "give --sun AZ,EL or --light X,Y,Z (repeatable), or --job JOB.yaml", param_hint="--sun/--light/--job"
        )
    spheres = [light_sphere(first, radius=radius, at=centre, other_keys=rest) for first, *rest in keys]
    document = sphere_row(spheres)
    save_document_or_png(document, output, size * len(spheres))
    say(f"wrote {output} ({len(spheres)} sphere{'s' if len(spheres) != 1 else ''})")


def _layer_count(job: Job) -> int:
    from svgshade.animation.frames import frame_layers
    from svgshade.io.safexml import parse_svg_bytes, read_limited

    assert job.layers_file is not None
    tree = parse_svg_bytes(read_limited(job.layers_file), job.layers_file)
    return len(frame_layers(tree.getroot(), job.invisible_layer))
