"""``svgshade demo``: shade the bundled drawing, to see svgshade work in one command."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def demo(
    output: Annotated[Path, typer.Option("-o", "--output", help="Folder for the demo's files (created).")] = Path(
        "svgshade-demo"
    ),
) -> None:
    """Shade the bundled drawing and animation, and say where the results went."""
    from svgshade import demo as library_demo

    result = library_demo.run(output)
    typer.echo(f"input:  {result.source}")
    typer.echo(f"shaded: {result.shaded}")
    typer.echo(f"animation job: {result.job}")
    typer.echo(f"shaded frames: {result.frames[0].parent}/ ({len(result.frames)} frames)")
    typer.echo(f"report: {result.report}")
    typer.echo(f"contact sheet: {result.sheet}")
    typer.echo(f"animated preview: {result.animation}")
