"""``svgshade render``: PNGs, an animated preview and a contact sheet of shaded SVGs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from svgshade.io.limits import DEFAULT_MAX_BYTES

from . import options
from .output import say


def render(
    inputs: Annotated[list[Path], typer.Argument(metavar="INPUT.svg...", help="SVG files, in frame order.")],
    output: Annotated[
        Path, typer.Option("-o", "--output", metavar="DIR", help="Folder for the PNGs (created).")
    ] = Path("."),
    png: Annotated[bool, typer.Option("--png", help="Write a PNG for each input into DIR.")] = False,
    gif: Annotated[
        Path | None, typer.Option("--gif", metavar="FILE", help="An animated .gif (or .png: APNG) of the inputs.")
    ] = None,
    sheet: Annotated[
        Path | None, typer.Option("--sheet", metavar="FILE", help="A contact sheet (PNG) with frame numbers.")
    ] = None,
    width: Annotated[int, typer.Option("--width", min=8, max=8192, help="Width of each render, pixels.")] = 320,
    fps: Annotated[float, typer.Option("--fps", min=0.1, max=100, help="Frames a second of the animation.")] = 12.0,
    max_bytes: options.MaxBytes = DEFAULT_MAX_BYTES,
) -> None:
    """Render shaded SVGs with resvg. Frames whose report.json says a shade was lost or is uncertain are marked."""
    from svgshade.animation.preview import animated, contact_sheet, render_files, review_flags, to_png_bytes
    from svgshade.io.files import atomic_write, make_folder

    if not (png or gif or sheet):
        raise typer.BadParameter(
            "say what to write: --png, --gif FILE and/or --sheet FILE", param_hint="--png/--gif/--sheet"
        )
    if sheet is not None and sheet.suffix.lower() != ".png":
        raise typer.BadParameter("a contact sheet is a .png file", param_hint="--sheet")
    images = render_files(inputs, width, options.limits(None, max_bytes))
    written = []
    if png:
        make_folder(output)
        for path, image in zip(inputs, images, strict=True):
            written.append(atomic_write(output / (path.stem + ".png"), to_png_bytes(image), inputs))
    if gif is not None:
        written.append(animated(images, gif, fps, inputs))
    if sheet is not None:
        labels = [f"{i}: {p.name}" for i, p in enumerate(inputs, start=1)]
        written.append(atomic_write(sheet, to_png_bytes(contact_sheet(images, labels, review_flags(inputs))), inputs))
    say(
        f"wrote {len(written)} file{'s' if len(written) != 1 else ''}"
        + (f" ({len(images)} PNGs in {output})" if png else "")
    )
