"""``svgshade demo``: shade the bundled drawing, to see svgshade work in one command."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .output import say


def demo(
    output: Annotated[Path, typer.Option("-o", "--output", help="Folder for the demo's files (created).")] = Path(
        "svgshade-demo"
    ),
) -> None:
    """Shade the bundled drawing and animation, and say where the results went."""
    from svgshade.apps import demo as library_demo

    result = library_demo.run(output)
    say(f"input:  {result.source}")
    say(f"shaded: {result.shaded}")
    say(f"animation job: {result.job}")
    say(f"shaded frames: {result.frames[0].parent}/ ({len(result.frames)} frames)")
    say(f"report: {result.report}")
    say(f"contact sheet: {result.sheet}")
    say(f"animated preview: {result.animation}")
