"""What the commands print: every line through :func:`svgshade.errors.printable`, so a file
name holding a newline or an ANSI escape can neither forge a line nor drive the terminal."""

from __future__ import annotations

import typer

from svgshade.errors import printable


def say(text: str, *, err: bool = False) -> None:
    """Print one line (to stderr with ``err``), its control characters escaped."""
    typer.echo(printable(text), err=err)
