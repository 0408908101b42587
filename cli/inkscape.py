"""``svgshade inkscape install``: put the Inkscape extension where Inkscape finds it."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .output import say

inkscape = typer.Typer(help="The Inkscape extension: Extensions > Shading > Shade... and Shade animation...")


@inkscape.command()
def install(
    folder: Annotated[
        Path | None,
        typer.Option(
            "--dir",
            metavar="DIR",
            help="The extensions folder (default: the user's, ~/.config/inkscape/extensions on Linux).",
        ),
    ] = None,
) -> None:
    """Install the extension; restart Inkscape to see Extensions > Shading."""
    from svgshade.apps.extension import install_extension

    written = install_extension(folder)
    say(f"installed the Inkscape extension in {written[0].parent}/ ({len(written)} files); restart Inkscape")
