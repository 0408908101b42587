"""What the commands print: every line through :func:`svgshade.errors.printable`, so a file
name holding a newline or an ANSI escape can neither forge a line nor drive the terminal.

A reader that stops reading (``svgshade areas IN -o MAP.png | head``) closes the pipe: what
follows is not printed, but the command goes on and writes its files, then exits as usual.
"""

from __future__ import annotations

import os
import sys

import typer

from svgshade.errors import printable


def say(text: str, *, err: bool = False) -> None:
    """Print one line (to stderr with ``err``), its control characters escaped."""
    emit(printable(text), err=err)


def warn(message: str) -> None:
    """One warning line on stderr: ``svgshade: warning: MESSAGE``."""
    say(f"svgshade: warning: {message}", err=True)


def emit(text: str, *, err: bool = False) -> None:
    """Print ``text`` as it is (a command's JSON); nothing, once its reader has gone."""
    try:
        typer.echo(text, err=err)
    except BrokenPipeError:
        _reader_gone(sys.stderr if err else sys.stdout)


def _reader_gone(stream: object) -> None:
    """Send the rest of what goes to ``stream`` nowhere: its reader closed the pipe, and the
    interpreter's last flush would otherwise fail again at exit."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        fileno = getattr(stream, "fileno", None)
        if callable(fileno):
            os.dup2(devnull, fileno())
    finally:
        os.close(devnull)
