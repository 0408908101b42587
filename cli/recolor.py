"""``svgshade recolor``: repaint an earlier palette-painted output for another palette."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .output import say


def recolor(
    source: Annotated[
        Path, typer.Argument(metavar="OUT.svg|OUT_DIR", help="An output shaded with --paint palette, or their folder.")
    ],
    palette: Annotated[
        Path, typer.Option("--palette", metavar="FILE.yaml", help="The palette to repaint every tone in.")
    ],
    output: Annotated[
        Path, typer.Option("-o", "--output", metavar="NEW.svg|NEW_DIR", help="Where to write (a file, or a folder).")
    ],
) -> None:
    """Repaint every tone of an earlier output for another palette, its geometry untouched:
    byte for byte what shading with that palette writes."""
    from svgshade.animation.job import load_palette
    from svgshade.apps.recolor import recolor as recolor_files

    done = recolor_files(source, output, load_palette(palette))
    say(f"recoloured {done.pieces} pieces in {len(done.outputs)} file{'s' if len(done.outputs) != 1 else ''}")
