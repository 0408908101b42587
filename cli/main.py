"""The ``svgshade`` command: typer app, error reporting, exit codes.

Exit codes: 0 done, 1 bad input (one line on stderr per mistake, nothing written),
2 bad usage (typer's own message), 3 a shade lost or uncertain with ``run --strict``, 70 a bug in svgshade.
"""

from __future__ import annotations

import functools
import os
import signal
import sys
from collections.abc import Callable
from types import FrameType
from typing import Annotated, Any

import typer
import typer.main

from svgshade import __version__
from svgshade.errors import InputError

from .areas import areas
from .demo import demo
from .entry import STOPPED_BY
from .inkscape import inkscape
from .preview import preview_light
from .recolor import recolor
from .render import render
from .run import run
from .shade import shade
from .studio import studio
from .sweep import sweep

app = typer.Typer(
    name="svgshade",
    help="2D cel shading for SVG line drawings: shades from one click, no 3D model.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    pretty_exceptions_show_locals=False,
)
app.command()(shade)
app.command()(run)
app.command()(sweep)
app.command("preview-light")(preview_light)
app.command()(render)
app.command()(recolor)
app.command()(areas)
app.command()(demo)
app.command()(studio)
app.add_typer(inkscape, name="inkscape")


def _version(value: bool) -> None:
    if value:
        typer.echo(f"svgshade {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool | None, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = None,
) -> None:
    """svgshade: shades and self-shadows for SVG line drawings (Hudon et al., 2018)."""


class Terminated(BaseException):
    """SIGTERM or a hang-up (``signum``), raised where the program is so that temporary
    files are cleaned up."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _terminate(signum: int, frame: FrameType | None) -> None:
    _stop_quietly_in_an_import(signum, frame)
    raise Terminated(signum)


def _interrupt(signum: int, frame: FrameType | None) -> None:
    _stop_quietly_in_an_import(signum, frame)
    raise KeyboardInterrupt()


def _stop_quietly_in_an_import(signum: int, frame: FrameType | None) -> None:
    """End the process at once when the signal came while a module was being imported.

    Raised there, it would come out as another exception (numpy re-raises what stopped
    its import as an ImportError, with the traceback in its message). Commands import
    the library before they read or write anything, and the library imports nothing
    later, so no output is half written during an import.
    """
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            sys.stderr.write(_stopped_line(signum) + "\n")
            sys.stderr.flush()
            os._exit(128 + signum)
        frame = frame.f_back


def main(argv: list[str] | None = None) -> int:
    """Run the app; input errors become one line on stderr and exit status 1."""
    handlers = {signum: _interrupt if signum == signal.SIGINT else _terminate for signum in STOPPED_BY}
    previous = {signum: signal.signal(signum, handler) for signum, handler in handlers.items()}
    try:
        return _main(argv)
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


@functools.cache
def command() -> Callable[..., Any]:
    """The app as one click command, built once: typer reads every command's signature to
    build it, which an in-process caller (the tests, a script) would otherwise pay each call.
    Called as typer calls it (``app()`` is ``get_command(app)(...)``), without typer's
    pretty exception hook, which the app turns off."""
    return typer.main.get_command(app)


def _main(argv: list[str] | None) -> int:
    try:
        result = command()(args=argv, prog_name="svgshade", standalone_mode=False)
    except InputError as exc:
        for line in str(exc).splitlines():  # a job file's mistakes come one to a line
            print(f"svgshade: error: {line}", file=sys.stderr)
        return 1
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        print("svgshade: aborted", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        return _stopped(signal.SIGINT)
    except Terminated as stop:
        return _stopped(stop.signum)
    except Exception as exc:  # click's usage errors arrive here too
        usage = _usage_error(exc)
        if usage is not None:
            return usage
        if os.environ.get("SVGSHADE_DEBUG"):
            raise
        print(
            f"svgshade: internal error: {type(exc).__name__}: {exc} (set SVGSHADE_DEBUG=1 for details)", file=sys.stderr
        )
        return 70
    if result == 128 + signal.SIGINT:
        # Typer turns a Ctrl-C into Exit(130) and, outside standalone mode, returns that
        # silently: no command of ours returns it, so it is the interruption, said in one line.
        return _stopped(signal.SIGINT)
    return result if isinstance(result, int) else 0


def _stopped(signum: int) -> int:
    """Say that a signal stopped the run, and return its exit status (128 + the signal)."""
    print(_stopped_line(signum), file=sys.stderr)
    return 128 + signum


def _stopped_line(signum: int) -> str:
    what = STOPPED_BY.get(signum, "interrupted")
    return f"svgshade: {what}; outputs already written are complete, the rest were not started"


def _usage_error(exc: Exception) -> int | None:
    """Print a click usage error the way click would, and return its exit code."""
    show = getattr(exc, "show", None)
    code = getattr(exc, "exit_code", None)
    if callable(show) and isinstance(code, int):
        show(file=sys.stderr)
        return code
    return None


if __name__ == "__main__":
    sys.exit(main())
